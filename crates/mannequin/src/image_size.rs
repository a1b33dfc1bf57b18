//! The one rule for the size of anything drawn: a rendered image, the viewer's window, a
//! script's `resize`.

/// Largest side and pixel count accepted: beyond them a size is a mistake, not a picture (a
/// device or display may allow even less, and says so when asked).
pub const MAX_SIDE: u32 = 16384;
pub const MAX_PIXELS: u64 = 64 << 20;

/// What is wrong with a size of `width` × `height` pixels, if anything.
pub fn check(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 {
        return Err("width and height must be at least 1 pixel".into());
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!("each side must be at most {MAX_SIDE} pixels"));
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(format!(
            "at most {} megapixels ({MAX_SIDE}x{} for instance)",
            MAX_PIXELS >> 20,
            MAX_PIXELS / u64::from(MAX_SIDE)
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_from_one_pixel_to_the_limits_pass() {
        assert!(check(1, 1).is_ok());
        assert!(check(MAX_SIDE, 4096).is_ok());
        assert!(check(0, 5).unwrap_err().contains("at least 1"));
        assert!(check(20000, 100).unwrap_err().contains("at most 16384"));
        assert!(check(100_000, 100_000)
            .unwrap_err()
            .contains("at most 16384"));
        assert!(check(16384, 16384).unwrap_err().contains("megapixels"));
    }
}
