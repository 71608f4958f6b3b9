//! File lines in words, for every message that names them: one formatter, in the style
//! each message has always used.

/// How a list of file lines is written. One formatter, three styles, because each keeps
/// the words its messages have always had.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    /// `line 4`, `lines 1–3, 7`: consecutive lines as ranges, at most eight ranges, then
    /// ` … (12 lines in all)` (warnings).
    Ranges,
    /// `line 4`, `lines 3, 4, 9`: each line, the first eight, then ` … (12 in all)` (the
    /// calibration's verdict).
    Each,
    /// `3, 4, 9`: the numbers alone, the first twenty, then `, … 5 more` (the survey
    /// correction's messages, which say `line(s)` or `lines` themselves).
    Numbers,
}

/// `lines` in words, in `style`.
pub fn line_list(lines: &[usize], style: LineStyle) -> String {
    let mut runs: Vec<(usize, usize)> = vec![];
    for &n in lines {
        match runs.last_mut() {
            Some((_, end)) if style == LineStyle::Ranges && *end + 1 == n => *end = n,
            _ => runs.push((n, n)),
        }
    }
    let cap = if style == LineStyle::Numbers { 20 } else { 8 };
    let mut shown: Vec<String> = runs.iter().take(cap).map(|&(a, b)| if a == b { a.to_string() } else { format!("{a}–{b}") }).collect();
    let over = runs.len() > cap;
    let word = if lines.len() == 1 { "line" } else { "lines" };
    match style {
        LineStyle::Numbers => {
            if over {
                shown.push(format!("… {} more", runs.len() - cap));
            }
            shown.join(", ")
        }
        LineStyle::Ranges => {
            let more = if over { format!(" … ({} lines in all)", lines.len()) } else { String::new() };
            format!("{word} {}{more}", shown.join(", "))
        }
        LineStyle::Each => {
            let more = if over { format!(" … ({} in all)", lines.len()) } else { String::new() };
            format!("{word} {}{more}", shown.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_style_writes_its_words() {
        let one = [7];
        let run: Vec<usize> = vec![3, 4, 5, 9];
        assert_eq!(line_list(&one, LineStyle::Ranges), "line 7");
        assert_eq!(line_list(&run, LineStyle::Ranges), "lines 3–5, 9");
        assert_eq!(line_list(&run, LineStyle::Each), "lines 3, 4, 5, 9");
        assert_eq!(line_list(&run, LineStyle::Numbers), "3, 4, 5, 9");
        let many: Vec<usize> = (1..=25).map(|i| 2 * i).collect();
        assert_eq!(line_list(&many, LineStyle::Ranges), "lines 2, 4, 6, 8, 10, 12, 14, 16 … (25 lines in all)");
        assert_eq!(line_list(&many, LineStyle::Each), "lines 2, 4, 6, 8, 10, 12, 14, 16 … (25 in all)");
        assert!(line_list(&many, LineStyle::Numbers).ends_with("38, 40, … 5 more"));
        let joined: Vec<usize> = (1..=30).collect();
        assert_eq!(line_list(&joined, LineStyle::Ranges), "lines 1–30");
    }
}
