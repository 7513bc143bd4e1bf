//! The study table as CSV (for pandas or R) and JSON.

use std::fmt::Write;

use super::{Stats, StudyTable, TrialSummary};
use crate::logs::session::TrialMark;

/// The definitions of the statistics, as printed under the Markdown tables.
pub const DEFINITIONS: &str = "A trial is the records of one session log with the same trial number, from its first \
record to its last `trial_marked` record, which decides its result; unmarked trials are not counted. \
Iterations: proposals up to and including the last confirmed one (all proposals when none was confirmed). \
Time: from the trial's start to its mark, in seconds. Per group: average iterations and average time are \
means over its marked trials; success rate % is 100 × successes / trials. Spread (SD: sample standard deviation; \
median; 95 % CI: mean ± t(0.975, n − 1) × SD / √n) is across participants in the per-interface tables (each \
participant's mean counts once, so n is the number of participants) and across trials in the per-participant \
tables. Ratings: each participant's mean answer per item on each interface, spread across participants; the 0–100 \
form maps the scale's lowest answer to 0 and its highest to 100.";

const CSV_HEADER: &str =
    "scope,participant,interface,trials,successes,average_iterations,success_rate_percent,average_time_s";
/// The spread columns, after the means, for each of iterations, time and success.
const SPREAD_COLUMNS: [&str; 4] = ["sd", "median", "ci95_low", "ci95_high"];
/// The statistics whose spread the CSV gives, in column order.
const SPREAD_OF: [&str; 3] = ["iterations", "time_s", "success_percent"];
/// The per-trial CSV's columns before the ratings.
const TRIAL_HEADER: &str = "participant,interface,trial,iterations,time_s,success";

impl StudyTable {
    /// One CSV table: a row per interface (`scope` = `interface`, empty `participant`), then a row
    /// per participant and interface (`scope` = `participant`), then a row per participant and
    /// interface with unmarked trials (`scope` = `unmarked`: `trials` counts them, the statistics
    /// are empty). Numbers at full precision.
    ///
    /// After the means come the spread columns (`iterations_sd`, `iterations_median`,
    /// `iterations_ci95_low`, `iterations_ci95_high`, then the same for `time_s` and
    /// `success_percent`), then per questionnaire item `<item>_mean`, `<item>_sd`, `<item>_ci95_low`,
    /// `<item>_ci95_high` and `<item>_100` (the mean in the 0–100 form), filled on interface rows.
    pub fn to_csv(&self) -> String {
        let mut csv = String::from(CSV_HEADER);
        for statistic in SPREAD_OF {
            for column in SPREAD_COLUMNS {
                let _ = write!(csv, ",{statistic}_{column}");
            }
        }
        for item in &self.rating_items {
            let _ = write!(csv, ",{item}_mean,{item}_sd,{item}_ci95_low,{item}_ci95_high,{item}_100");
        }
        csv.push('\n');
        let empty_ratings = ",".repeat(5 * self.rating_items.len());
        for row in &self.interfaces {
            csv_row(&mut csv, "interface", "", row.interface.id(), &row.stats);
            for item in &self.rating_items {
                match self.ratings.iter().find(|rating| rating.interface == row.interface && rating.item == *item) {
                    Some(r) => {
                        let (score, percent) = (&r.score, &r.score_100.mean);
                        let _ = write!(
                            csv,
                            ",{},{},{},{},{percent}",
                            score.mean, score.sd, score.ci95_low, score.ci95_high
                        );
                    }
                    None => csv.push_str(",,,,,"),
                }
            }
            csv.push('\n');
        }
        for row in &self.participants {
            csv_row(&mut csv, "participant", &row.participant, row.interface.id(), &row.stats);
            let _ = writeln!(csv, "{empty_ratings}");
        }
        for row in &self.unmarked {
            let empty_spread = ",".repeat(SPREAD_OF.len() * SPREAD_COLUMNS.len());
            let (participant, interface) = (csv_field(&row.participant), row.interface.id());
            let _ = writeln!(csv, "unmarked,{participant},{interface},{},,,,{empty_spread}{empty_ratings}", row.trials);
        }
        csv
    }

    /// One CSV row per marked trial, in log order, for pandas or R: participant, interface,
    /// trial, iterations, time (s), success (1 or 0), then one column per questionnaire item with
    /// the trial's own answer, else its block's (empty when the block was not rated).
    pub fn to_trials_csv(&self) -> String {
        let mut csv = String::from(TRIAL_HEADER);
        for item in &self.rating_items {
            let _ = write!(csv, ",{item}");
        }
        csv.push('\n');
        for trial in &self.trials {
            trial_row(&mut csv, trial, &self.rating_items);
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
}

fn trial_row(csv: &mut String, trial: &TrialSummary, items: &[String]) {
    let success = u8::from(trial.mark == TrialMark::Success);
    let _ = write!(
        csv,
        "{},{},{},{},{},{success}",
        csv_field(&trial.participant),
        trial.interface.id(),
        trial.trial,
        trial.iterations,
        trial.time_s
    );
    for item in items {
        csv.push(',');
        if let Some(value) = trial.ratings.as_ref().and_then(|set| set.value(item)) {
            let _ = write!(csv, "{value}");
        }
    }
    csv.push('\n');
}

/// The means of `stats` and their spread, without the line's end.
fn csv_row(csv: &mut String, scope: &str, participant: &str, interface: &str, stats: &Stats) {
    let _ = write!(
        csv,
        "{scope},{},{interface},{},{},{},{},{}",
        csv_field(participant),
        stats.trials,
        stats.successes,
        stats.average_iterations,
        stats.success_rate_percent,
        stats.average_time_s
    );
    for spread in [&stats.iterations, &stats.time_s, &stats.success_percent] {
        let _ = write!(csv, ",{},{},{},{}", spread.sd, spread.median, spread.ci95_low, spread.ci95_high);
    }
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
    fn csv_has_one_row_per_interface_then_per_participant_then_per_unmarked_group_with_the_spread() {
        let csv = StudyTable::from_sessions(&three_sessions()).to_csv();
        assert_eq!(
            csv,
            "scope,participant,interface,trials,successes,average_iterations,success_rate_percent,average_time_s,\
             iterations_sd,iterations_median,iterations_ci95_low,iterations_ci95_high,\
             time_s_sd,time_s_median,time_s_ci95_low,time_s_ci95_high,\
             success_percent_sd,success_percent_median,success_percent_ci95_low,success_percent_ci95_high\n\
             interface,,nl,3,2,2,66.66666666666667,70,1.0606601717798212,2.25,-7.279499999999999,11.779499999999999,\
             53.033008588991066,82.5,-393.975,558.975,70.71067811865476,50,-585.3,685.3\n\
             interface,,draw,1,1,1,100,50,0,1,1,1,0,50,50,50,0,100,100,100\n\
             participant,P01,nl,2,2,1.5,100,45,0.7071067811865476,1.5,-4.853,7.853,\
             21.213203435596427,45,-145.58999999999997,235.58999999999997,0,100,100,100\n\
             participant,P01,draw,1,1,1,100,50,0,1,1,1,0,50,50,50,0,100,100,100\n\
             participant,P02,nl,1,0,3,0,120,0,3,3,3,0,120,120,120,0,0,0,0\n\
             unmarked,P02,nl,1,,,,,,,,,,,,,,,,\n"
        );
    }

    #[test]
    fn the_per_trial_csv_has_one_row_per_trial_with_its_ratings() {
        let csv = StudyTable::from_sessions(&super::super::tests::rated_sessions()).to_trials_csv();
        assert_eq!(
            csv,
            "participant,interface,trial,iterations,time_s,success,satisfied,easy\n\
             P01,nl,1,1,2,1,5,4\nP01,nl,2,1,1,1,5,4\nP02,nl,1,1,2,1,3,2\nP02,nl,2,1,1,1,4,4\n"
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
