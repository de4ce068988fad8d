//! The machine a benchmark ran on, recorded with its figures: timings mean little without the
//! adapter, its driver, the CPU (which runs the reference, and the adapter itself on lavapipe) and
//! the date.

use crate::gpu::GpuContext;
use serde::Serialize;
use std::time::{SystemTime, UNIX_EPOCH};

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Machine {
    /// `GpuContext::describe()`: name, backend, device type and driver in one line.
    pub adapter: String,
    pub gpu_name: String,
    pub backend: String,
    pub device_type: String,
    pub driver: String,
    pub timestamps: bool,
    /// Invocations per workgroup of the particle passes.
    pub workgroup_size: u32,
    pub cpu: String,
    /// Threads the CPU offers this process.
    pub cpu_threads: usize,
    /// UTC date of the run, YYYY-MM-DD.
    pub date: String,
}

impl Machine {
    pub fn describe(ctx: &GpuContext) -> Self {
        let info = &ctx.info;
        let driver = [info.driver.as_str(), info.driver_info.as_str()]
            .iter()
            .filter(|s| !s.is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(" ");
        Self {
            adapter: ctx.describe(),
            gpu_name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver,
            timestamps: ctx.has_timestamps(),
            workgroup_size: ctx.workgroup_size,
            cpu: cpu_model(),
            cpu_threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            date: utc_date(SystemTime::now()),
        }
    }
}

/// The CPU's model name from /proc/cpuinfo (Linux), or "unknown CPU" elsewhere.
fn cpu_model() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    cpuinfo
        .lines()
        .find_map(|line| {
            let (key, value) = line.split_once(':')?;
            (key.trim() == "model name").then(|| value.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".to_string())
}

/// The proleptic Gregorian date (UTC) of `time`, from the days since 1970-01-01 by Hinnant's
/// civil-from-days algorithm (eras of 400 years, years starting on 1 March).
fn utc_date(time: SystemTime) -> String {
    let days = time.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs() / 86_400) as i64;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z - era * 146_097;
    let year_of_era = (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let shifted_month = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * shifted_month + 2) / 5 + 1;
    let month = if shifted_month < 10 { shifted_month + 3 } else { shifted_month - 9 };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn dates_come_out_in_the_gregorian_calendar() {
        let at = |seconds: u64| utc_date(UNIX_EPOCH + Duration::from_secs(seconds));
        assert_eq!(at(0), "1970-01-01");
        assert_eq!(at(951_782_400), "2000-02-29");
        assert_eq!(at(1_709_251_199), "2024-02-29");
        assert_eq!(at(1_798_675_200), "2026-12-31");
    }
}
