//! UTC wall-clock times as the store keeps them: milliseconds since 1970, written as RFC 3339
//! with milliseconds and a `Z` (`2026-12-17T10:31:05.123Z`, which sorts as it reads), and read
//! back from a date or a date and time. Civil dates by H. Hinnant's algorithms.

/// Milliseconds since 1970-01-01T00:00:00Z.
pub type UnixMs = i64;

/// The wall clock now, ms since 1970 UTC (0 if the clock is before 1970).
pub fn now_ms() -> UnixMs {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis().min(i64::MAX as u128) as i64)
}

fn civil(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = i64::from((m + 9) % 12);
    let doy = (153 * mp + 2) / 5 + i64::from(d) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

struct Parts {
    y: i64,
    mo: u32,
    d: u32,
    h: i64,
    mi: i64,
    s: i64,
    ms: i64,
}

fn parts(t: UnixMs) -> Parts {
    let (days, rest) = (t.div_euclid(86_400_000), t.rem_euclid(86_400_000));
    let (y, mo, d) = civil(days);
    Parts { y, mo, d, h: rest / 3_600_000, mi: rest / 60_000 % 60, s: rest / 1000 % 60, ms: rest % 1000 }
}

/// `2026-12-17T10:31:05.123Z`.
pub fn format(t: UnixMs) -> String {
    let p = parts(t);
    format!("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", p.y, p.mo, p.d, p.h, p.mi, p.s, p.ms)
}

/// The Q-DAS notation of K0004, `DD.MM.YYYY/HH:MM:SS` (here in UTC).
pub fn format_qdas(t: UnixMs) -> String {
    let p = parts(t);
    format!("{:02}.{:02}.{:04}/{:02}:{:02}:{:02}", p.d, p.mo, p.y, p.h, p.mi, p.s)
}

/// Reads `YYYY-MM-DD`, optionally followed by `T` (or a space) and `HH:MM`, `HH:MM:SS` or
/// `HH:MM:SS.fff`, and an optional `Z`; always UTC. `what` names the value in the error.
pub fn parse(text: &str, what: &str) -> Result<UnixMs, String> {
    let bad = |why: &str| format!("{what} {text:?} is not a UTC date or time ({why}); write YYYY-MM-DD or YYYY-MM-DDTHH:MM[:SS[.fff]][Z]");
    let s = text.trim().strip_suffix('Z').unwrap_or(text.trim());
    let (date, time) = match s.split_once(['T', ' ']) {
        Some((d, t)) => (d, Some(t)),
        None => (s, None),
    };
    let num = |t: &str, lo: i64, hi: i64, name: &str| -> Result<i64, String> {
        let v: i64 = if t.bytes().all(|b| b.is_ascii_digit()) && !t.is_empty() { t.parse().map_err(|_| bad(name))? } else { return Err(bad(name)) };
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(bad(&format!("{name} {v} is outside {lo}..{hi}")))
        }
    };
    let ymd: Vec<&str> = date.split('-').collect();
    let [y, mo, d] = ymd[..] else { return Err(bad("the date needs year, month and day")) };
    let (y, mo) = (num(y, 1970, 9999, "year")?, num(mo, 1, 12, "month")? as u32);
    let days_in_month = days_from_civil(y + i64::from(mo == 12), mo % 12 + 1, 1) - days_from_civil(y, mo, 1);
    let d = num(d, 1, days_in_month, "day")? as u32;
    let mut ms = days_from_civil(y, mo, d) * 86_400_000;
    if let Some(time) = time {
        let (hms, frac) = match time.split_once('.') {
            Some((a, f)) => (a, Some(f)),
            None => (time, None),
        };
        let f: Vec<&str> = hms.split(':').collect();
        let (h, mi, sec) = match f[..] {
            [h, m] => (h, m, "0"),
            [h, m, s] => (h, m, s),
            _ => return Err(bad("the time needs hours and minutes")),
        };
        ms += num(h, 0, 23, "hour")? * 3_600_000 + num(mi, 0, 59, "minute")? * 60_000 + num(sec, 0, 59, "second")? * 1000;
        if let Some(frac) = frac {
            if frac.len() > 3 {
                return Err(bad("at most milliseconds"));
            }
            ms += num(frac, 0, 999, "fraction")? * 10i64.pow(3 - frac.len() as u32);
        }
    }
    Ok(ms)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_known_instants() {
        assert_eq!(format(0), "1970-01-01T00:00:00.000Z");
        assert_eq!(format(951_782_400_000), "2000-02-29T00:00:00.000Z");
        assert_eq!(format(1_797_503_465_123), "2026-12-17T10:31:05.123Z");
        assert_eq!(format_qdas(1_797_503_465_123), "17.12.2026/10:31:05");
    }

    #[test]
    fn parses_what_it_formats_and_plain_dates() {
        for t in [0, 951_782_400_000, 1_797_503_465_123, 4_102_444_799_999] {
            assert_eq!(parse(&format(t), "--since"), Ok(t));
        }
        assert_eq!(parse("2026-12-17", "--since"), Ok(1_797_465_600_000));
        assert_eq!(parse("2026-12-17 10:31", "--since"), Ok(1_797_503_460_000));
        assert_eq!(parse("2026-12-17T10:31:05.1Z", "--since"), Ok(1_797_503_465_100));
    }

    #[test]
    fn refuses_impossible_dates_naming_the_flag() {
        for t in ["2026-02-29", "2026-13-01", "17.12.2026", "2026-12-17T24:00", "yesterday", "2026-12-17T10:31:05.1234"] {
            let e = parse(t, "--since").unwrap_err();
            assert!(e.starts_with("--since") && e.contains(t), "{e}");
        }
    }
}
