//! The experimenter's analysis: the paper's results table from the records, its statistics,
//! and its figures.

pub(crate) mod beliefs;
pub(crate) mod cohort;
pub(crate) mod diagnosis;
pub(crate) mod export;
pub(crate) mod flow;
pub(crate) mod horizon;
pub(crate) mod plots;
pub(crate) mod screen;
pub(crate) mod stats;
pub(crate) mod table;
pub(crate) mod table_text;
pub(crate) mod tidy;
pub(crate) mod write_error;

// What the analysis offers outside it; its modules stay private, so that this list is the whole.
pub use beliefs::{between_groups, plain as beliefs_text, svg as beliefs_svg};
pub use cohort::{
    AnsweredPair, Cohort, Comparison, Exclusion, LoadError, LoadOptions, NotAFolder, Participant,
    PhaseData, Site, first_difference, from_records as cohort_from_records, load as load_cohort,
    load_all as load_cohorts, record_protocols,
};
pub use diagnosis::{Diagnosis, diagnose_record, plain as diagnosis_text};
pub use export::{csv as write_csv, json_lines as write_json_lines};
pub use flow::{Flow, GroupFlow, Summary, flow, text as flow_text};
pub use horizon::{
    Crossover, Curve, armse_by_horizon, compare as compare_horizons, curves as horizon_curves,
    pool as pool_horizons, render as horizon_text, svg as horizon_svg,
};
pub use plots::svg as box_plots_svg;
pub use screen::{counts as counts_line, render as table_screen};
pub use stats::{Method, TestResult, mann_whitney_u, wilcoxon};
pub use table::{Line, Test, Unconverged, table};
pub use table_text::{plain as table_text, side_by_side};
pub use tidy::{
    Exported, Field, ForeignKey, Kind as FieldKind, TABLES, Table, datapackage, export,
};
pub use write_error::{PngError, WriteError, png_beside, png_of_svg};
