//! The release date of a sounding, read from its metadata's date text
//! ("2006-01-19 05:03:00 UTC", "2011-05-22 12:00 UTC"): the time between two releases of a
//! verdict's pair, and the month a season's statistics group a sounding by.

/// A sounding's release time (UTC), to the minute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct ReleaseTime {
    /// Year.
    pub year: i32,
    /// Month, 1 to 12.
    pub month: u32,
    /// Day of the month, 1 to 31.
    pub day: u32,
    /// Hour, 0 to 23.
    pub hour: u32,
    /// Minute, 0 to 59.
    pub minute: u32,
}

impl ReleaseTime {
    /// The release time of a date text beginning "YYYY-MM-DD" and optionally " HH:MM"
    /// (UTC); None for any other text ("1963 (reconstructed)", "not applicable").
    pub fn parse(text: &str) -> Option<ReleaseTime> {
        let t = text.trim();
        let num = |s: &str| s.parse::<u32>().ok();
        let (date, rest) = t.split_at(t.find(' ').unwrap_or(t.len()));
        let mut d = date.split('-');
        let year = d.next()?.parse::<i32>().ok()?;
        let month = num(d.next()?)?;
        let day = num(d.next()?)?;
        if d.next().is_some() || !(1..=12).contains(&month) || !(1..=31).contains(&day) {
            return None;
        }
        let (mut hour, mut minute) = (0, 0);
        if let Some(clock) = rest.split_whitespace().next().filter(|c| c.contains(':')) {
            let mut c = clock.split(':');
            hour = num(c.next()?)?;
            minute = num(c.next()?)?;
            if hour > 23 || minute > 59 {
                return None;
            }
        }
        Some(ReleaseTime {
            year,
            month,
            day,
            hour,
            minute,
        })
    }

    /// Hours since 1970-01-01 00:00 UTC.
    pub fn hours_since_epoch(&self) -> f64 {
        days_from_civil(self.year, self.month, self.day) as f64 * 24.0
            + self.hour as f64
            + self.minute as f64 / 60.0
    }

    /// The month as "YYYY-MM".
    pub fn year_month(&self) -> String {
        format!("{:04}-{:02}", self.year, self.month)
    }
}

/// Days since 1970-01-01 of a civil date (H. Hinnant's algorithm).
fn days_from_civil(y: i32, m: u32, d: u32) -> i64 {
    let y = i64::from(y) - i64::from(m <= 2);
    let era = y.div_euclid(400);
    let yoe = y.rem_euclid(400);
    let mp = (i64::from(m) + 9) % 12;
    let doy = (153 * mp + 2) / 5 + i64::from(d) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn release_times_of_the_readers_date_texts() {
        let a = ReleaseTime::parse("2006-01-19 05:03:00 UTC").unwrap();
        let b = ReleaseTime::parse("2006-01-19 11:20:00 UTC").unwrap();
        assert!((b.hours_since_epoch() - a.hours_since_epoch() - (6.0 + 17.0 / 60.0)).abs() < 1e-9);
        assert_eq!(a.year_month(), "2006-01");
        let w = ReleaseTime::parse("2011-05-22 12:00 UTC").unwrap();
        assert_eq!((w.hour, w.minute), (12, 0));
        // 2000-03-01 is day 11,017 since 1970-01-01 (a leap-century date)
        assert_eq!(days_from_civil(2000, 3, 1), 11_017);
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert!(ReleaseTime::parse("1963 (reconstructed; the paper gives no date)").is_none());
        assert!(ReleaseTime::parse("not applicable (synthetic)").is_none());
        assert!(ReleaseTime::parse("2006-13-01").is_none());
    }
}
