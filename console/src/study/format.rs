//! The study table as CSV (for pandas or R), JSON and Markdown.

use std::fmt::Write;

use super::{Stats, StudyTable};

/// The definitions of the statistics, as printed under the Markdown tables.
pub const DEFINITIONS: &str = "A trial is the records of one session log with the same trial number, from its first \
record to its last `trial_marked` record, which decides its result; unmarked trials are not counted. \
Iterations: proposals up to and including the last confirmed one (all proposals when none was confirmed). \
Time: from the trial's start to its mark, in seconds. Per group: average iterations and average time are \
means over its marked trials; success rate % is 100 × successes / trials.";

const CSV_HEADER: &str =
    "scope,participant,interface,trials,successes,average_iterations,success_rate_percent,average_time_s";

impl StudyTable {
    /// One CSV table: a row per interface (`scope` = `interface`, empty `participant`), then a row
    /// per participant and interface (`scope` = `participant`), then a row per participant and
    /// interface with unmarked trials (`scope` = `unmarked`: `trials` counts them, the statistics
    /// are empty). Numbers at full precision.
    pub fn to_csv(&self) -> String {
        let mut csv = format!("{CSV_HEADER}\n");
        for row in &self.interfaces {
            csv_row(&mut csv, "interface", "", row.interface.id(), &row.stats);
        }
        for row in &self.participants {
            csv_row(&mut csv, "participant", &row.participant, row.interface.id(), &row.stats);
        }
        for row in &self.unmarked {
            let _ = writeln!(csv, "unmarked,{},{},{},,,,", csv_field(&row.participant), row.interface.id(), row.trials);
        }
        csv
    }

    /// The table as pretty-printed JSON: `sessions`, `unmarked_trials`, `interfaces` and
    /// `participants` (each row with the fields of the CSV).
    pub fn to_json(&self) -> String {
        let mut json = serde_json::to_string_pretty(self).expect("a study table is plain data and always serialises");
        json.push('\n');
        json
    }

    /// A report: the per-interface table as in the paper, the per-participant table, and a
    /// footnote with the definitions.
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
        md.push_str("\n## Per participant\n\n");
        md.push_str(
            "| Participant | Interface | Trials | Avg. iterations | Success rate % | Avg. time (s) |\n|---|---|---:|---:|---:|---:|\n",
        );
        for row in &self.participants {
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                row.participant.replace('|', "\\|"),
                row.interface.display_name(),
                markdown_stats(&row.stats)
            );
        }
        if !self.unmarked.is_empty() {
            md.push_str("\n## Unmarked trials (not counted)\n\n| Participant | Interface | Trials |\n|---|---|---|\n");
            for row in &self.unmarked {
                let numbers: Vec<String> = row.trial_numbers.iter().map(u32::to_string).collect();
                let _ = writeln!(
                    md,
                    "| {} | {} | {} |",
                    row.participant.replace('|', "\\|"),
                    row.interface.display_name(),
                    numbers.join(", ")
                );
            }
        }
        let _ = writeln!(md, "\n[^definitions]: {DEFINITIONS}");
        md
    }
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

fn csv_row(csv: &mut String, scope: &str, participant: &str, interface: &str, stats: &Stats) {
    let _ = writeln!(
        csv,
        "{scope},{},{interface},{},{},{},{},{}",
        csv_field(participant),
        stats.trials,
        stats.successes,
        stats.average_iterations,
        stats.success_rate_percent,
        stats.average_time_s
    );
}

/// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a line break.
fn csv_field(value: &str) -> String {
    if value.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", value.replace('"', "\"\""))
    } else {
        value.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::three_sessions;
    use super::*;

    #[test]
    fn csv_has_one_row_per_interface_then_per_participant_then_per_unmarked_group() {
        let csv = StudyTable::from_sessions(&three_sessions()).to_csv();
        assert_eq!(
            csv,
            "scope,participant,interface,trials,successes,average_iterations,success_rate_percent,average_time_s\n\
             interface,,nl,3,2,2,66.66666666666667,70\n\
             interface,,draw,1,1,1,100,50\n\
             participant,P01,nl,2,2,1.5,100,45\n\
             participant,P01,draw,1,1,1,100,50\n\
             participant,P02,nl,1,0,3,0,120\n\
             unmarked,P02,nl,1,,,,\n"
        );
    }

    #[test]
    fn csv_quotes_a_participant_id_with_a_comma() {
        assert_eq!(csv_field("Smith, J"), "\"Smith, J\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("P01"), "P01");
    }

    #[test]
    fn markdown_shows_the_papers_columns_and_the_definitions() {
        let md = StudyTable::from_sessions(&three_sessions()).to_markdown();
        assert!(md.contains("3 session logs, 4 marked trials (1 unmarked trial not counted).[^definitions]"), "{md}");
        assert!(md.contains("| Interface | Trials | Avg. iterations | Success rate % | Avg. time (s) |"), "{md}");
        assert!(md.contains("| NL | 3 | 2.00 | 66.67 | 70.0 |"), "{md}");
        assert!(md.contains("| Draw | 1 | 1.00 | 100.00 | 50.0 |"), "{md}");
        assert!(md.contains("| P02 | NL | 1 | 3.00 | 0.00 | 120.0 |"), "{md}");
        assert!(md.trim_end().ends_with(&format!("[^definitions]: {DEFINITIONS}")), "{md}");
    }

    #[test]
    fn json_holds_both_tables_with_named_fields() {
        let json: serde_json::Value =
            serde_json::from_str(&StudyTable::from_sessions(&three_sessions()).to_json()).unwrap();
        assert_eq!(json["sessions"], 3);
        assert_eq!(json["unmarked_trials"], 1);
        assert_eq!(json["interfaces"][1]["interface"], "draw");
        assert_eq!(json["interfaces"][1]["average_time_s"], 50.0);
        assert_eq!(json["participants"][2]["participant"], "P02");
        assert_eq!(json["participants"][2]["success_rate_percent"], 0.0);
    }
}
