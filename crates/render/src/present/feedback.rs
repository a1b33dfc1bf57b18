//! Presentation feedback from the driver, when it has any, fed into the [`EyeBook`].

use std::ffi::CStr;
use std::time::{Duration, Instant};

use ash::vk;

use super::eyes::{EyeBook, RefreshReport, TimingSource};
use crate::swapchain::SwapchainError;

/// Device extensions that give feedback, best first (enable them when the device has them).
pub const PRESENT_ID: &CStr = ash::khr::present_id::NAME;
pub const PRESENT_WAIT: &CStr = ash::khr::present_wait::NAME;
pub const DISPLAY_TIMING: &CStr = ash::google::display_timing::NAME;

/// How long to wait for an image to reach the screen when the refresh period is unknown.
const UNKNOWN_PERIOD_WAIT: Duration = Duration::from_millis(50);

/// What a present carries so that feedback can name it later.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentLabel {
    None,
    /// `VK_KHR_present_id`.
    Id(u64),
    /// `VK_GOOGLE_display_timing`'s 32-bit present id.
    Timing(u32),
}

enum Source {
    PresentWait(ash::khr::present_wait::Device),
    DisplayTiming {
        loader: ash::google::display_timing::Device,
        /// The driver's clock (ns) at the first report, and our clock when we read it.
        anchor: Option<(u64, Instant)>,
    },
    None,
}

/// The driver's presentation feedback, or counting when there is none.
pub struct Feedback {
    source: Source,
    /// The newest present whose display we have already learnt of.
    seen: u64,
}

impl Feedback {
    /// Uses present-wait when both `VK_KHR_present_id` and `VK_KHR_present_wait` (with their
    /// features) are enabled on the device, else display timing when enabled, else nothing.
    pub fn new(
        instance: &ash::Instance,
        device: &ash::Device,
        present_wait_enabled: bool,
        display_timing_enabled: bool,
    ) -> Feedback {
        let source = if present_wait_enabled {
            Source::PresentWait(ash::khr::present_wait::Device::new(instance, device))
        } else if display_timing_enabled {
            Source::DisplayTiming {
                loader: ash::google::display_timing::Device::new(instance, device),
                anchor: None,
            }
        } else {
            Source::None
        };
        Feedback { source, seen: 0 }
    }

    pub fn timing_source(&self) -> TimingSource {
        match self.source {
            Source::PresentWait(_) => TimingSource::PresentWait,
            Source::DisplayTiming { .. } => TimingSource::DisplayTiming,
            Source::None => TimingSource::None,
        }
    }

    /// The label the next present must carry.
    pub fn label(&self, present_id: u64) -> PresentLabel {
        match self.source {
            Source::PresentWait(_) => PresentLabel::Id(present_id),
            // Display timing ids are 32-bit; wrapping after 2^32 presents is harmless here.
            Source::DisplayTiming { .. } => PresentLabel::Timing(present_id as u32),
            Source::None => PresentLabel::None,
        }
    }

    /// The display's refresh period, when the driver says.
    pub fn refresh_period(&self, swapchain: vk::SwapchainKHR) -> Option<Duration> {
        match &self.source {
            Source::DisplayTiming { loader, .. } => {
                // SAFETY: valid swapchain of the device the loader was made for.
                let cycle = unsafe { loader.get_refresh_cycle_duration(swapchain) }.ok()?;
                Some(Duration::from_nanos(cycle.refresh_duration)).filter(|p| !p.is_zero())
            }
            _ => None,
        }
    }

    /// Before drawing the next image: learns which presents reached the screen, and declares
    /// repeated refreshes. With present-wait this waits (at most two refreshes) for the last
    /// present, so one image is in flight and the next one's refresh is known.
    pub fn collect(
        &mut self,
        swapchain: vk::SwapchainKHR,
        book: &mut EyeBook,
        period: Option<Duration>,
        out: &mut Vec<RefreshReport>,
    ) -> Result<(), SwapchainError> {
        let last_presented = book.next_present_id().saturating_sub(1);
        match &mut self.source {
            Source::None => {}
            Source::PresentWait(loader) => {
                if last_presented > self.seen {
                    let timeout = period.map_or(UNKNOWN_PERIOD_WAIT, |p| p * 2);
                    let nanos = u64::try_from(timeout.as_nanos()).unwrap_or(u64::MAX);
                    // SAFETY: valid swapchain; the id was given to one of its presents.
                    match unsafe { loader.wait_for_present(swapchain, last_presented, nanos) } {
                        Ok(()) => {
                            book.displayed(last_presented, Instant::now(), out);
                            self.seen = last_presented;
                        }
                        Err(vk::Result::TIMEOUT) => {}
                        // Out of date: the swapchain is recreated and the book reset.
                        Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {}
                        Err(result) => {
                            return Err(SwapchainError::Vulkan {
                                call: "vkWaitForPresentKHR",
                                result,
                            })
                        }
                    }
                }
            }
            Source::DisplayTiming { loader, anchor } => {
                // SAFETY: valid swapchain of the device the loader was made for.
                let timings = unsafe { loader.get_past_presentation_timing(swapchain) }.map_err(
                    |result| SwapchainError::Vulkan {
                        call: "vkGetPastPresentationTimingGOOGLE",
                        result,
                    },
                )?;
                let now = Instant::now();
                for timing in timings {
                    let (anchor_ns, anchor_at) =
                        *anchor.get_or_insert((timing.actual_present_time, now));
                    let offset = timing.actual_present_time.saturating_sub(anchor_ns);
                    let at = anchor_at + Duration::from_nanos(offset);
                    // Rebuild the 64-bit id from the 32-bit one, near the newest present.
                    let id = widen_present_id(timing.present_id, last_presented);
                    book.displayed(id, at, out);
                    self.seen = self.seen.max(id);
                }
            }
        }
        book.tick(Instant::now(), out);
        Ok(())
    }

    /// Starts over after the swapchain was recreated (present ids of the old one are gone).
    pub fn reset(&mut self, book: &mut EyeBook) {
        self.seen = book.next_present_id().saturating_sub(1);
        if let Source::DisplayTiming { anchor, .. } = &mut self.source {
            *anchor = None;
        }
        book.reset_screen();
    }
}

/// The 64-bit present id whose low 32 bits are `low`, at or below `newest`.
fn widen_present_id(low: u32, newest: u64) -> u64 {
    let candidate = (newest & !0xFFFF_FFFF) | u64::from(low);
    if candidate > newest {
        candidate.saturating_sub(1 << 32)
    } else {
        candidate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_timing_ids_widen_to_the_newest_present() {
        assert_eq!(widen_present_id(5, 7), 5);
        assert_eq!(
            widen_present_id(u32::MAX, (1 << 32) + 2),
            u64::from(u32::MAX)
        );
        assert_eq!(widen_present_id(1, (1 << 32) + 2), (1 << 32) + 1);
    }
}
