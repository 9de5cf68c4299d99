//! What can go wrong in a manifest, a lock file or a run, with the fields each message names,
//! so callers can react to a kind of problem without parsing text.

use linkbots_message::one_line;
use std::path::PathBuf;

/// An error of this crate. Display gives the message a user sees (`file: problem` or
/// `stage "NAME": problem`), the cause's text included; `source()` is the cause too.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The manifest file could not be read.
    #[error("{}: cannot read manifest: {source}", one_line(.path.display()), source = one_line(.source))]
    ReadManifest {
        /// The manifest file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The manifest is not valid TOML.
    #[error("{}:{line}: not valid TOML: {message}", one_line(.path.display()), message = one_line(.message))]
    Syntax {
        /// The manifest file.
        path: PathBuf,
        /// Line of the error (1-based).
        line: usize,
        /// The parser's message, one line.
        message: String,
    },
    /// A top-level key the manifest does not define.
    #[error("{}: unknown top-level key `{key}`; allowed: root, lock, description, [profile.NAME], [[stage]]", one_line(.path.display()), key = one_line(.key))]
    UnknownKey {
        /// The manifest file.
        path: PathBuf,
        /// The key.
        key: String,
    },
    /// `profile` is not a table of tables.
    #[error("{}: [profile.NAME] must be tables", one_line(.path.display()))]
    ProfilesNotTables {
        /// The manifest file.
        path: PathBuf,
    },
    /// `[profile.NAME]` is not a table.
    #[error("{}: profile \"{profile}\" must be a table", one_line(.path.display()), profile = one_line(.profile))]
    ProfileNotTable {
        /// The manifest file.
        path: PathBuf,
        /// The profile's name.
        profile: String,
    },
    /// A profile's `workdir` is not a string (a path).
    #[error("{}: profile \"{profile}\": workdir must be a path (a string)", one_line(.path.display()), profile = one_line(.profile))]
    WorkdirNotString {
        /// The manifest file.
        path: PathBuf,
        /// The profile's name.
        profile: String,
    },
    /// No `[profile.NAME]` table at all.
    #[error("{}: no [profile.NAME] table: define at least one profile", one_line(.path.display()))]
    NoProfile {
        /// The manifest file.
        path: PathBuf,
    },
    /// No `[[stage]]` tables at all.
    #[error("{}: no [[stage]] tables", one_line(.path.display()))]
    NoStages {
        /// The manifest file.
        path: PathBuf,
    },
    /// A `[[stage]]` entry is not a table.
    #[error("{}: stage {index} is not a table", one_line(.path.display()))]
    StageNotTable {
        /// The manifest file.
        path: PathBuf,
        /// Position of the entry (0-based).
        index: usize,
    },
    /// A stage has no `name`.
    #[error("{}: stage {index} has no name", one_line(.path.display()))]
    StageWithoutName {
        /// The manifest file.
        path: PathBuf,
        /// Position of the stage (0-based).
        index: usize,
    },
    /// A stage has no `kind`.
    #[error("{}: stage \"{stage}\" has no kind", one_line(.path.display()), stage = one_line(.stage))]
    StageWithoutKind {
        /// The manifest file.
        path: PathBuf,
        /// The stage.
        stage: String,
    },
    /// A stage's `inputs` or `outputs` is not a list of strings.
    #[error("{}: stage \"{stage}\": {key} must be a list of paths{}", one_line(.path.display()), one_line(strings_note(*.item_not_string)), stage = one_line(.stage), key = one_line(.key))]
    NotPathList {
        /// The manifest file.
        path: PathBuf,
        /// The stage.
        stage: String,
        /// `inputs` or `outputs`.
        key: String,
        /// True when it is a list but an item is not a string.
        item_not_string: bool,
    },
    /// A stage declares no outputs (so it could never be fresh).
    #[error("{}: stage \"{stage}\" declares no outputs", one_line(.path.display()), stage = one_line(.stage))]
    NoOutputs {
        /// The manifest file.
        path: PathBuf,
        /// The stage.
        stage: String,
    },
    /// Two stages share a name.
    #[error("{}: two stages are named \"{stage}\"", one_line(.path.display()), stage = one_line(.stage))]
    DuplicateStage {
        /// The manifest file.
        path: PathBuf,
        /// The name.
        stage: String,
    },
    /// Two stages write the same output.
    #[error("{}: stages \"{first}\" and \"{second}\" both write {output}", one_line(.path.display()), first = one_line(.first), second = one_line(.second), output = one_line(.output))]
    DuplicateOutput {
        /// The manifest file.
        path: PathBuf,
        /// The stage that declared it first.
        first: String,
        /// The stage that declared it again.
        second: String,
        /// The output path, as written.
        output: String,
    },
    /// An input no stage makes and that does not exist.
    #[error("{}: stage \"{stage}\": input {input} is produced by no stage and does not exist ({})", one_line(.path.display()), one_line(.resolved.display()), stage = one_line(.stage), input = one_line(.input))]
    UnmadeInput {
        /// The manifest file.
        path: PathBuf,
        /// The stage reading it.
        stage: String,
        /// The input, as written.
        input: String,
        /// The input, resolved against the manifest's root.
        resolved: PathBuf,
    },
    /// A stage depends on its own outputs.
    #[error("{}: stage \"{stage}\" is on a cycle (it depends on its own outputs)", one_line(.path.display()), stage = one_line(.stage))]
    Cycle {
        /// The manifest file.
        path: PathBuf,
        /// A stage on the cycle.
        stage: String,
    },
    /// The profile asked for is not in the manifest.
    #[error("{}: unknown profile \"{profile}\"; the manifest defines: {defined:?}", one_line(.path.display()), profile = one_line(.profile))]
    UnknownProfile {
        /// The manifest file.
        path: PathBuf,
        /// The profile asked for.
        profile: String,
        /// The profiles the manifest defines.
        defined: Vec<String>,
    },
    /// A stage asked for (`--only`) is not in the manifest.
    #[error("{}: no stage \"{stage}\"; {}", one_line(.path.display()), one_line(stage_hint(.close, .defined)), stage = one_line(.stage))]
    UnknownStage {
        /// The manifest file.
        path: PathBuf,
        /// The name asked for.
        stage: String,
        /// Stage names close to it (may be empty).
        close: Vec<String>,
        /// Every stage name.
        defined: Vec<String>,
    },
    /// The shared lock of before per-profile locks could not be renamed to the profile's lock.
    #[error("cannot rename the shared lock {} to {}: {source}", one_line(.from.display()), one_line(.to.display()), source = one_line(.source))]
    AdoptLock {
        /// The old shared lock.
        from: PathBuf,
        /// The profile's lock.
        to: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Another `linkbots reproduce` (or Slurm driver) of this profile is running: it holds the
    /// writer lock beside the profile's lock.
    #[error("{}: another linkbots reproduce of this profile is running (it holds this lock): wait for it to finish or stop it, then run again; finished stages are kept", one_line(.path.display()))]
    Busy {
        /// The writer lock.
        path: PathBuf,
    },
    /// The writer lock beside the profile's lock cannot be opened or taken.
    #[error("{}: cannot take the writer lock: {source}", one_line(.path.display()), source = one_line(.source))]
    Hold {
        /// The writer lock.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The lock file exists but could not be read.
    #[error("{}: cannot read lock file: {source}", one_line(.path.display()), source = one_line(.source))]
    ReadLock {
        /// The lock file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The lock file is not valid TOML.
    #[error("{}: corrupt lock file ({source}); delete it to rerun everything", one_line(.path.display()), source = one_line(.source))]
    CorruptLock {
        /// The lock file.
        path: PathBuf,
        /// The parser's error.
        source: toml::de::Error,
    },
    /// The lock file could not be written.
    #[error("{}: cannot write lock file: {source}", one_line(.path.display()), source = one_line(.source))]
    WriteLock {
        /// The lock file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file could not be read while hashing.
    #[error("cannot read {}: {source}", one_line(.path.display()), source = one_line(.source))]
    ReadFile {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A directory could not be listed while hashing.
    #[error("cannot list {}: {source}", one_line(.path.display()), source = one_line(.source))]
    ListDir {
        /// The directory.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// An input of a stage about to run does not exist.
    #[error("stage \"{stage}\": input {} does not exist", one_line(.input.display()), stage = one_line(.stage))]
    MissingInput {
        /// The stage.
        stage: String,
        /// The input, resolved.
        input: PathBuf,
    },
    /// Hashing an input of a stage failed.
    #[error("stage \"{stage}\": {source}", stage = one_line(.stage), source = one_line(.source))]
    HashInput {
        /// The stage.
        stage: String,
        /// The hashing error.
        source: Box<Error>,
    },
    /// An output's directory could not be created.
    #[error("stage \"{stage}\": cannot create {}: {source}", one_line(.dir.display()), stage = one_line(.stage), source = one_line(.source))]
    CreateDir {
        /// The stage.
        stage: String,
        /// The directory.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The executor failed a stage.
    #[error("stage \"{stage}\" failed: {message} (run `linkbots reproduce` again once that is fixed: finished stages and blocks are kept)", stage = one_line(.stage), message = one_line(.message))]
    StageFailed {
        /// The stage.
        stage: String,
        /// The executor's message.
        message: String,
    },
    /// A stage finished without writing every declared output.
    #[error("stage \"{stage}\" finished but did not write all of its outputs {outputs:?}", stage = one_line(.stage))]
    OutputsNotWritten {
        /// The stage.
        stage: String,
        /// Its declared outputs, as written.
        outputs: Vec<String>,
    },
    /// A worker thread panicked while holding shared state; the text says which.
    #[error("{inner}", inner = one_line(.0))]
    Poisoned(&'static str),
}

/// The `(strings)` of a path list whose items are not strings.
fn strings_note(item_not_string: bool) -> &'static str {
    if item_not_string { " (strings)" } else { "" }
}

/// What to say after an unknown stage name: the close names, or every name.
fn stage_hint(close: &[String], defined: &[String]) -> String {
    if close.is_empty() {
        format!("the manifest defines: {}", defined.join(", "))
    } else {
        format!("did you mean: {}", close.join(", "))
    }
}
