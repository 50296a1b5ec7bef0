//! A command's outputs (issue 15): every output path is claimed before any work, against every
//! input and every other output; files are written first and stdout last, through the writer
//! that takes a closed pipe as a quiet end.

use std::path::{Path, PathBuf};

use super::{Failure, output_failed};
use crate::output::{OutputDir, OutputError, OutputSet, OutputTarget};
use crate::report::PlanReport;

impl From<OutputError> for Failure {
    fn from(e: OutputError) -> Self {
        if e.is_closed() {
            Failure::Closed
        } else if e.is_refusal() {
            Failure::BadInput(e.to_string())
        } else {
            Failure::Output(e.to_string())
        }
    }
}

/// The inputs and claimed outputs of one command.
pub(super) struct Claims {
    set: OutputSet,
}

impl Claims {
    /// The claims of a command reading `inputs` (each with the files it names: a scenario's
    /// map, a ROS YAML's image).
    pub(super) fn new<P: AsRef<Path>>(inputs: &[P]) -> Claims {
        let mut set = OutputSet::new(&[]);
        for input in inputs {
            for file in crate::map::input_files(input.as_ref()) {
                set.add_input(&file);
            }
        }
        Claims { set }
    }

    /// Adds one more input file (as it is, without the files it names).
    pub(super) fn add_input(&mut self, path: &Path) {
        self.set.add_input(path);
    }

    /// Claims the output `path` of `flag`, if given.
    pub(super) fn claim(
        &mut self,
        path: Option<&Path>,
        flag: &str,
    ) -> Result<Option<OutputTarget>, Failure> {
        Ok(path.map(|p| self.set.claim(p, flag)).transpose()?)
    }

    /// Claims the output folder `path` of `flag`.
    pub(super) fn claim_dir(&mut self, path: &Path, flag: &str) -> Result<OutputDir, Failure> {
        Ok(self.set.claim_dir(path, flag)?)
    }
}

/// Whether `target` is stdout (`-`): then nothing else goes there.
pub(super) fn is_stdout(target: Option<&OutputTarget>) -> bool {
    target.is_some_and(OutputTarget::is_stdout)
}

/// Writes `text` to stdout (a closed reader is a quiet end, [`Failure::Closed`]).
pub(super) fn print(text: &str) -> Result<(), Failure> {
    Ok(crate::output::stdout_write(text.as_bytes())?)
}

/// Where the file `name` of an output folder will be once committed (for messages).
pub(super) fn final_path(dir: &OutputDir, written: &Path) -> PathBuf {
    match written.strip_prefix(dir.path()) {
        Ok(rel) => dir.target().join(rel),
        Err(_) => written.to_path_buf(),
    }
}

/// The claimed outputs of one `plan`/`replan` run, the method's or a `--planner`'s (`--rrd`,
/// `--json`; `--figure` is the method's alone).
pub(super) struct Outputs {
    pub(super) rrd: Option<OutputTarget>,
    pub(super) json: Option<OutputTarget>,
}

/// Writes `report` as JSON to `target` (a file, a device or stdout), if given.
pub(super) fn write_json(
    target: Option<&OutputTarget>,
    report: &PlanReport,
) -> Result<(), Failure> {
    let Some(target) = target else {
        return Ok(());
    };
    let text = serde_json::to_vec_pretty(report).map_err(|e| output_failed(target.path(), e))?;
    Ok(target.write(&text)?)
}
