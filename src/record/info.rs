//! What produced a recording: its name and properties, so that several `.rrd` files opened
//! together (`rerun a.rrd b.rrd`, one application id `gullpath`, one blueprint layout) are told
//! apart. The name starts with what distinguishes runs (ε, optimiser, seed; then scenario and
//! query), because the viewer's Sources panel cuts names at about 17 characters.

use rerun::RecordingStream;

use super::entity;

/// The commit the binary was built from (`git describe --always --tags` at build time, or the
/// crate version when that was not available; see build.rs).
pub const BUILD: &str = env!("GULLPATH_GIT_DESCRIBE");

/// A recording's name and its properties, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    pub name: String,
    pub fields: Vec<(&'static str, String)>,
}

impl RunInfo {
    /// A recording named `name` with the command line and the build as its first properties.
    pub fn new(name: impl Into<String>) -> Self {
        RunInfo {
            name: name.into(),
            fields: vec![("command_line", command_line())],
        }
    }

    /// Adds a property.
    pub fn with(mut self, key: &'static str, value: impl ToString) -> Self {
        self.fields.push((key, value.to_string()));
        self
    }

    /// The value of a property.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.fields
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The properties as a Markdown table (the `configuration` document).
    pub fn markdown(&self) -> String {
        let mut out = format!("**{}**\n\n| property | value |\n|---|---|\n", self.name);
        for (k, v) in self.fields.iter().chain([&("commit", BUILD.to_string())]) {
            out.push_str(&format!("| {k} | `{}` |\n", v.replace('|', "\\|")));
        }
        out
    }

    /// Sends the name, the properties (`/__properties/gullpath`, one text field each, plus
    /// `commit`) and the `configuration` document (static).
    pub fn send(&self, rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        rec.send_recording_name(self.name.as_str())?;
        let mut values = rerun::AnyValues::default();
        for (k, v) in self.fields.iter().chain([&("commit", BUILD.to_string())]) {
            values = values.with_component::<rerun::components::Text>(*k, [v.as_str()]);
        }
        rec.send_property("gullpath", &values)?;
        rec.log_static(
            entity::CONFIGURATION,
            &rerun::TextDocument::from_markdown(self.markdown()),
        )
    }
}

/// The command line as typed (arguments with spaces or quotes in single quotes).
pub fn command_line() -> String {
    std::env::args()
        .enumerate()
        .map(|(i, a)| {
            let a = if i == 0 {
                std::path::Path::new(&a)
                    .file_name()
                    .map_or(a.clone(), |f| f.to_string_lossy().into_owned())
            } else {
                a
            };
            if a.is_empty() || a.contains([' ', '\'', '"', '\t']) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn properties_keep_their_order_and_add_the_commit() {
        let info = RunInfo::new("ε=0.2 isoa seed1 map_s1 q2")
            .with("scenario", "map_s1")
            .with("epsilon_m", 0.2);
        assert_eq!(info.fields[0].0, "command_line");
        assert_eq!(info.get("epsilon_m"), Some("0.2"));
        let md = info.markdown();
        assert!(md.starts_with("**ε=0.2 isoa"), "{md}");
        assert!(md.contains("| commit |"), "{md}");
        assert!(!BUILD.is_empty());
    }
}
