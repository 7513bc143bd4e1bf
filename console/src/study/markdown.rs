//! The study table as a Markdown report: the paper's tables, each followed by its spread, the
//! ratings, the unmarked trials and the planned blocks still missing.

use std::fmt::Write;

use super::format::DEFINITIONS;
use super::spread::Spread;
use super::{Stats, StudyTable};
use crate::logs::session::Interface;

const SPREAD_HEADER: &str =
    "| Iterations SD | median | 95 % CI | Success % SD | 95 % CI | Time (s) SD | median | 95 % CI |";
const SPREAD_ALIGN: &str = "---:|---:|---:|---:|---:|---:|---:|---:|";

impl StudyTable {
    /// A report: the per-interface table as in the paper and its spread across participants, the
    /// per-participant table and its spread across trials, the ratings, the unmarked trials, the
    /// missing planned blocks, and a footnote with the definitions.
    pub fn to_markdown(&self) -> String {
        let mut md = String::from("# Study results\n\n");
        let trials = self.marked_trials();
        let _ = write!(
            md,
            "{} session log{}, {trials} marked trial{}",
            self.sessions,
            plural(self.sessions),
            plural(trials)
        );
        if self.unmarked_trials > 0 {
            let _ =
                write!(md, " ({} unmarked trial{} not counted)", self.unmarked_trials, plural(self.unmarked_trials));
        }
        md.push_str(".[^definitions]\n\n## Per interface\n\n");
        md.push_str(
            "| Interface | Trials | Avg. iterations | Success rate % | Avg. time (s) |\n|---|---:|---:|---:|---:|\n",
        );
        for row in &self.interfaces {
            let _ = writeln!(md, "| {} | {} |", row.interface.display_name(), markdown_stats(&row.stats));
        }
        let _ = writeln!(md, "\nSpread across participants:\n\n| Interface | Participants {SPREAD_HEADER}");
        let _ = writeln!(md, "|---|---:|{SPREAD_ALIGN}");
        for row in &self.interfaces {
            let name = row.interface.display_name();
            let _ = writeln!(md, "| {name} | {} | {} |", row.stats.iterations.n, markdown_spread(&row.stats));
        }
        md.push_str("\n## Per participant\n\n");
        md.push_str(
            "| Participant | Interface | Trials | Avg. iterations | Success rate % | Avg. time (s) |\n|---|---|---:|---:|---:|---:|\n",
        );
        for row in &self.participants {
            let (participant, name) = (escape(&row.participant), row.interface.display_name());
            let _ = writeln!(md, "| {participant} | {name} | {} |", markdown_stats(&row.stats));
        }
        let _ = writeln!(md, "\nSpread across trials:\n\n| Participant | Interface {SPREAD_HEADER}");
        let _ = writeln!(md, "|---|---|{SPREAD_ALIGN}");
        for row in &self.participants {
            let (participant, name) = (escape(&row.participant), row.interface.display_name());
            let _ = writeln!(md, "| {participant} | {name} | {} |", markdown_spread(&row.stats));
        }
        self.ratings_markdown(&mut md);
        self.gaps_markdown(&mut md);
        let _ = writeln!(md, "\n[^definitions]: {DEFINITIONS}");
        md
    }

    fn ratings_markdown(&self, md: &mut String) {
        if self.ratings.is_empty() {
            return;
        }
        md.push_str("\n## Ratings\n\n| Interface | Item | Participants | Mean | SD | Median | 95 % CI | 0–100 |\n");
        md.push_str("|---|---|---:|---:|---:|---:|---:|---:|\n");
        for row in &self.ratings {
            let score = &row.score;
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:.2} | {:.2} | {:.1} | {} | {:.1} |",
                row.interface.display_name(),
                row.item,
                score.n,
                score.mean,
                score.sd,
                score.median,
                interval(score, 2),
                row.score_100.mean
            );
        }
    }

    fn gaps_markdown(&self, md: &mut String) {
        if !self.unmarked.is_empty() {
            md.push_str("\n## Unmarked trials (not counted)\n\n| Participant | Interface | Trials |\n|---|---|---|\n");
            for row in &self.unmarked {
                let numbers: Vec<String> = row.trial_numbers.iter().map(u32::to_string).collect();
                let (participant, name) = (escape(&row.participant), row.interface.display_name());
                let _ = writeln!(md, "| {participant} | {name} | {} |", numbers.join(", "));
            }
        }
        if !self.missing.is_empty() {
            md.push_str(
                "\n## Planned blocks missing\n\n| Participant | Block | Interface | Marked trials | Planned |\n",
            );
            md.push_str("|---|---:|---|---:|---:|\n");
            for row in &self.missing {
                let (participant, name) = (escape(&row.participant), Interface::display_name(row.interface));
                let _ = writeln!(md, "| {participant} | {} | {name} | {} | {} |", row.block, row.marked, row.planned);
            }
        }
    }
}

fn escape(text: &str) -> String {
    text.replace('|', "\\|")
}

fn plural(count: usize) -> &'static str {
    if count == 1 { "" } else { "s" }
}

fn markdown_stats(stats: &Stats) -> String {
    format!(
        "{} | {:.2} | {:.2} | {:.1}",
        stats.trials, stats.average_iterations, stats.success_rate_percent, stats.average_time_s
    )
}

fn interval(spread: &Spread, decimals: usize) -> String {
    format!("{:.decimals$} – {:.decimals$}", spread.ci95_low, spread.ci95_high)
}

fn markdown_spread(stats: &Stats) -> String {
    let (iterations, success, time) = (&stats.iterations, &stats.success_percent, &stats.time_s);
    format!(
        "{:.2} | {:.2} | {} | {:.1} | {} | {:.1} | {:.1} | {}",
        iterations.sd,
        iterations.median,
        interval(iterations, 2),
        success.sd,
        interval(success, 1),
        time.sd,
        time.median,
        interval(time, 1)
    )
}

#[cfg(test)]
mod tests {
    use super::super::tests::{rated_sessions, three_sessions};
    use super::*;

    #[test]
    fn markdown_gives_each_table_its_spread() {
        let md = StudyTable::from_sessions(&three_sessions()).to_markdown();
        assert!(md.contains("Spread across participants:"), "{md}");
        // NL: participants' iterations 1.5 and 3 (SD 1.06, CI 2.25 ± 12.706 × 0.75).
        assert!(md.contains("| NL | 2 | 1.06 | 2.25 | -7.28 – 11.78 |"), "{md}");
        assert!(md.contains("| P01 | NL | 0.71 | 1.50 | -4.85 – 7.85 |"), "{md}");
    }

    #[test]
    fn markdown_lists_the_ratings_per_interface_and_item() {
        let md = StudyTable::from_sessions(&rated_sessions()).to_markdown();
        assert!(md.contains("| NL | easy | 2 | 3.50 | 0.71 | 3.5 | -2.85 – 9.85 | 62.5 |"), "{md}");
    }
}
