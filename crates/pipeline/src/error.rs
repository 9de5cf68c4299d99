//! What can go wrong in a manifest, a lock file or a run, with the fields each message names,
//! so callers can react to a kind of problem without parsing text.

use std::fmt;
use std::path::PathBuf;

/// An error of this crate. Display gives the message a user sees (`file: problem` or
/// `stage "NAME": problem`).
#[derive(Debug)]
pub enum Error {
    /// The manifest file could not be read.
    ReadManifest {
        /// The manifest file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The manifest is not valid TOML.
    Syntax {
        /// The manifest file.
        path: PathBuf,
        /// The parser's error.
        source: toml::de::Error,
    },
    /// A top-level key the manifest does not define.
    UnknownKey {
        /// The manifest file.
        path: PathBuf,
        /// The key.
        key: String,
    },
    /// `profile` is not a table of tables.
    ProfilesNotTables {
        /// The manifest file.
        path: PathBuf,
    },
    /// `[profile.NAME]` is not a table.
    ProfileNotTable {
        /// The manifest file.
        path: PathBuf,
        /// The profile's name.
        profile: String,
    },
    /// A profile's `workdir` is not a string (a path).
    WorkdirNotString {
        /// The manifest file.
        path: PathBuf,
        /// The profile's name.
        profile: String,
    },
    /// No `[profile.NAME]` table at all.
    NoProfile {
        /// The manifest file.
        path: PathBuf,
    },
    /// No `[[stage]]` tables at all.
    NoStages {
        /// The manifest file.
        path: PathBuf,
    },
    /// A `[[stage]]` entry is not a table.
    StageNotTable {
        /// The manifest file.
        path: PathBuf,
        /// Position of the entry (0-based).
        index: usize,
    },
    /// A stage has no `name`.
    StageWithoutName {
        /// The manifest file.
        path: PathBuf,
        /// Position of the stage (0-based).
        index: usize,
    },
    /// A stage has no `kind`.
    StageWithoutKind {
        /// The manifest file.
        path: PathBuf,
        /// The stage.
        stage: String,
    },
    /// A stage's `inputs` or `outputs` is not a list of strings.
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
    NoOutputs {
        /// The manifest file.
        path: PathBuf,
        /// The stage.
        stage: String,
    },
    /// Two stages share a name.
    DuplicateStage {
        /// The manifest file.
        path: PathBuf,
        /// The name.
        stage: String,
    },
    /// Two stages write the same output.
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
    Cycle {
        /// The manifest file.
        path: PathBuf,
        /// A stage on the cycle.
        stage: String,
    },
    /// The profile asked for is not in the manifest.
    UnknownProfile {
        /// The manifest file.
        path: PathBuf,
        /// The profile asked for.
        profile: String,
        /// The profiles the manifest defines.
        defined: Vec<String>,
    },
    /// A stage asked for (`--only`) is not in the manifest.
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
    AdoptLock {
        /// The old shared lock.
        from: PathBuf,
        /// The profile's lock.
        to: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The lock file exists but could not be read.
    ReadLock {
        /// The lock file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The lock file is not valid TOML.
    CorruptLock {
        /// The lock file.
        path: PathBuf,
        /// The parser's error.
        source: toml::de::Error,
    },
    /// The lock file could not be written.
    WriteLock {
        /// The lock file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file could not be read while hashing.
    ReadFile {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A directory could not be listed while hashing.
    ListDir {
        /// The directory.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// An input of a stage about to run does not exist.
    MissingInput {
        /// The stage.
        stage: String,
        /// The input, resolved.
        input: PathBuf,
    },
    /// Hashing an input of a stage failed.
    HashInput {
        /// The stage.
        stage: String,
        /// The hashing error.
        source: Box<Error>,
    },
    /// An output's directory could not be created.
    CreateDir {
        /// The stage.
        stage: String,
        /// The directory.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The executor failed a stage.
    StageFailed {
        /// The stage.
        stage: String,
        /// The executor's message.
        message: String,
    },
    /// A stage finished without writing every declared output.
    OutputsNotWritten {
        /// The stage.
        stage: String,
        /// Its declared outputs, as written.
        outputs: Vec<String>,
    },
    /// A worker thread panicked while holding shared state; the text says which.
    Poisoned(&'static str),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Error::*;
        match self {
            ReadManifest { path, source } => {
                write!(f, "{}: cannot read manifest: {source}", path.display())
            }
            Syntax { path, source } => write!(f, "{}: not valid TOML: {source}", path.display()),
            UnknownKey { path, key } => write!(
                f,
                "{}: unknown top-level key `{key}`; allowed: root, lock, description, [profile.NAME], [[stage]]",
                path.display()
            ),
            ProfilesNotTables { path } => {
                write!(f, "{}: [profile.NAME] must be tables", path.display())
            }
            ProfileNotTable { path, profile } => {
                write!(
                    f,
                    "{}: profile \"{profile}\" must be a table",
                    path.display()
                )
            }
            WorkdirNotString { path, profile } => write!(
                f,
                "{}: profile \"{profile}\": workdir must be a path (a string)",
                path.display()
            ),
            NoProfile { path } => write!(
                f,
                "{}: no [profile.NAME] table: define at least one profile",
                path.display()
            ),
            NoStages { path } => write!(f, "{}: no [[stage]] tables", path.display()),
            StageNotTable { path, index } => {
                write!(f, "{}: stage {index} is not a table", path.display())
            }
            StageWithoutName { path, index } => {
                write!(f, "{}: stage {index} has no name", path.display())
            }
            StageWithoutKind { path, stage } => {
                write!(f, "{}: stage \"{stage}\" has no kind", path.display())
            }
            NotPathList {
                path,
                stage,
                key,
                item_not_string,
            } => {
                let strings = if *item_not_string { " (strings)" } else { "" };
                write!(
                    f,
                    "{}: stage \"{stage}\": {key} must be a list of paths{strings}",
                    path.display()
                )
            }
            NoOutputs { path, stage } => {
                write!(
                    f,
                    "{}: stage \"{stage}\" declares no outputs",
                    path.display()
                )
            }
            DuplicateStage { path, stage } => {
                write!(f, "{}: two stages are named \"{stage}\"", path.display())
            }
            DuplicateOutput {
                path,
                first,
                second,
                output,
            } => write!(
                f,
                "{}: stages \"{first}\" and \"{second}\" both write {output}",
                path.display()
            ),
            UnmadeInput {
                path,
                stage,
                input,
                resolved,
            } => write!(
                f,
                "{}: stage \"{stage}\": input {input} is produced by no stage and does not exist ({})",
                path.display(),
                resolved.display()
            ),
            Cycle { path, stage } => write!(
                f,
                "{}: stage \"{stage}\" is on a cycle (it depends on its own outputs)",
                path.display()
            ),
            UnknownProfile {
                path,
                profile,
                defined,
            } => write!(
                f,
                "{}: unknown profile \"{profile}\"; the manifest defines: {defined:?}",
                path.display()
            ),
            UnknownStage {
                path,
                stage,
                close,
                defined,
            } => {
                let (what, names) = if close.is_empty() {
                    ("the manifest defines", defined)
                } else {
                    ("did you mean", close)
                };
                write!(
                    f,
                    "{}: no stage \"{stage}\"; {what}: {}",
                    path.display(),
                    names.join(", ")
                )
            }
            AdoptLock { from, to, source } => write!(
                f,
                "cannot rename the shared lock {} to {}: {source}",
                from.display(),
                to.display()
            ),
            ReadLock { path, source } => {
                write!(f, "{}: cannot read lock file: {source}", path.display())
            }
            CorruptLock { path, source } => write!(
                f,
                "{}: corrupt lock file ({source}); delete it to rerun everything",
                path.display()
            ),
            WriteLock { path, source } => {
                write!(f, "{}: cannot write lock file: {source}", path.display())
            }
            ReadFile { path, source } => write!(f, "cannot read {}: {source}", path.display()),
            ListDir { path, source } => write!(f, "cannot list {}: {source}", path.display()),
            MissingInput { stage, input } => write!(
                f,
                "stage \"{stage}\": input {} does not exist",
                input.display()
            ),
            HashInput { stage, source } => write!(f, "stage \"{stage}\": {source}"),
            CreateDir { stage, dir, source } => write!(
                f,
                "stage \"{stage}\": cannot create {}: {source}",
                dir.display()
            ),
            StageFailed { stage, message } => write!(f, "stage \"{stage}\" failed: {message}"),
            OutputsNotWritten { stage, outputs } => write!(
                f,
                "stage \"{stage}\" finished but did not write all of its outputs {outputs:?}"
            ),
            Poisoned(what) => f.write_str(what),
        }
    }
}

// The cause's text is part of Display (the messages users see), so `source` stays empty rather
// than making error reporters print it twice; the cause is still a public field.
impl std::error::Error for Error {}
