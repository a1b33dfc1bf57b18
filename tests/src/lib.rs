//! End-to-end tests of the `mannequin` binary live in `tests/`.
