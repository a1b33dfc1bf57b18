//! Decimal text to `f32`, correctly rounded. The common motion value (`-12.8335`: at most
//! 7 significant digits and 10 decimals, no exponent) takes a fast path: the digits as an
//! integer m ≤ 2^24 and 10^k (k ≤ 10) are both exact in `f32`, so one IEEE division m / 10^k
//! is the correctly rounded result (Clinger's fast path). Anything else goes to the standard
//! library's parser, which is also correctly rounded.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NumberError {
    /// Not a decimal number.
    NotNumber,
    /// A number, but infinite or NaN once read (`inf`, `nan`, `1e39`).
    NotFinite,
}

const EXACT_POWERS: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];
const EXACT_MANTISSA: u64 = 1 << 24;

pub(crate) fn is_space(byte: u8) -> bool {
    matches!(byte, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)
}

/// Reads the token at the start of `bytes` (it ends at the first white space or at the end).
/// Returns the value and the token's length in bytes.
#[inline(always)]
pub(crate) fn parse_token(bytes: &[u8]) -> (Result<f32, NumberError>, usize) {
    match fast_path(bytes) {
        Some((value, len)) => (Ok(value), len),
        None => parse_token_slowly(bytes),
    }
}

#[cold]
#[inline(never)]
fn parse_token_slowly(bytes: &[u8]) -> (Result<f32, NumberError>, usize) {
    let len = bytes
        .iter()
        .position(|&b| is_space(b))
        .unwrap_or(bytes.len());
    (slow_path(bytes.get(..len).unwrap_or(&[])), len)
}

/// Digits from `bytes[start..]` into `mantissa` (wrapping: the caller refuses more than 19
/// digits); returns where they end.
#[inline(always)]
fn digits(bytes: &[u8], start: usize, mantissa: &mut u64) -> usize {
    let mut i = start;
    while let Some(digit) = bytes
        .get(i)
        .map(|b| b.wrapping_sub(b'0'))
        .filter(|d| *d < 10)
    {
        *mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(digit));
        i += 1;
    }
    i
}

/// `[+-]digits[.digits]` followed by white space or the end, within the exact range.
#[inline(always)]
fn fast_path(bytes: &[u8]) -> Option<(f32, usize)> {
    let (negative, start) = match bytes.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let mut mantissa: u64 = 0;
    let mut end = digits(bytes, start, &mut mantissa);
    let integer_digits = end - start;
    let mut decimals = 0;
    if bytes.get(end) == Some(&b'.') {
        let fraction = end + 1;
        end = digits(bytes, fraction, &mut mantissa);
        decimals = end - fraction;
    }
    // 19 digits always fit in a u64.
    let count = integer_digits + decimals;
    let ended = bytes.get(end).is_none_or(|&b| is_space(b));
    if count == 0 || count > 19 || mantissa > EXACT_MANTISSA || !ended {
        return None;
    }
    let power = *EXACT_POWERS.get(decimals)?;
    let value = mantissa as f32 / power;
    Some((if negative { -value } else { value }, end))
}

fn slow_path(token: &[u8]) -> Result<f32, NumberError> {
    // The standard parser also takes `inf`, `nan` and `infinity`: those are refused below.
    let text = std::str::from_utf8(token).map_err(|_| NumberError::NotNumber)?;
    let value: f32 = text.parse().map_err(|_| NumberError::NotNumber)?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NumberError::NotFinite)
    }
}

/// A token that must be a whole number (a frame or channel count).
pub(crate) fn parse_count(token: &[u8]) -> Option<u64> {
    if token.is_empty() || !token.iter().all(u8::is_ascii_digit) {
        return None;
    }
    std::str::from_utf8(token).ok()?.parse().ok()
}

/// A token that must be a finite number in `f64` (the frame time).
pub(crate) fn parse_f64(token: &[u8]) -> Result<f64, NumberError> {
    let text = std::str::from_utf8(token).map_err(|_| NumberError::NotNumber)?;
    let value: f64 = text.parse().map_err(|_| NumberError::NotNumber)?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NumberError::NotFinite)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> Result<f32, NumberError> {
        let (value, len) = parse_token(text.as_bytes());
        assert_eq!(len, text.len(), "{text}");
        value
    }

    #[test]
    fn agrees_with_the_standard_parser_bit_for_bit() {
        // A small generator of number texts: fast-path shapes and the slow ones around them.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..100_000 {
            let r = next();
            let int_digits = (r % 9) as usize;
            let frac_digits = ((r >> 8) % 13) as usize;
            let mut text = String::new();
            if r & (1 << 20) != 0 {
                text.push('-');
            }
            for k in 0..int_digits {
                text.push(char::from(b'0' + ((next() >> (k % 8)) % 10) as u8));
            }
            if frac_digits > 0 || int_digits == 0 {
                text.push('.');
                for k in 0..frac_digits.max(1) {
                    text.push(char::from(b'0' + ((next() >> (k % 8)) % 10) as u8));
                }
            }
            if r & (1 << 21) != 0 {
                text.push_str(&format!("e{}", (next() % 80) as i32 - 40));
            }
            let expected: f32 = text.parse().unwrap();
            match value(&text) {
                Ok(v) => assert_eq!(v.to_bits(), expected.to_bits(), "{text}"),
                Err(NumberError::NotFinite) => assert!(!expected.is_finite(), "{text}"),
                Err(e) => panic!("{text}: {e:?}"),
            }
        }
    }

    #[test]
    fn halfway_cases_and_long_mantissas_round_like_the_standard_parser() {
        for text in [
            "16777217",
            "16777216",
            "0.16777217",
            "1.00000005960464477539062500001",
            "3.4028235e38",
            "1.17549435e-38",
            "1e-45",
            "-0.0000",
            ".0083333",
            "5.",
            "+7.125",
            "123456789012345678901234567890",
        ] {
            let expected: f32 = text.parse().unwrap();
            assert_eq!(value(text).unwrap().to_bits(), expected.to_bits(), "{text}");
        }
    }

    #[test]
    fn refuses_what_is_not_a_finite_number() {
        for text in ["inf", "-inf", "NaN", "infinity", "1e39", "-3.5e38"] {
            assert_eq!(value(text), Err(NumberError::NotFinite), "{text}");
        }
        for text in [
            "", "-", ".", "1.2.3", "1,5", "0x10", "1.#INF", "--1", "e5", "12a",
        ] {
            assert_eq!(value(text), Err(NumberError::NotNumber), "{text}");
        }
    }

    #[test]
    fn a_token_ends_at_white_space() {
        let (value, len) = parse_token(b"-1.5\r\n2");
        assert_eq!((value, len), (Ok(-1.5), 4));
        let (value, len) = parse_token(b"2e1\t9");
        assert_eq!((value, len), (Ok(20.0), 3));
    }
}
