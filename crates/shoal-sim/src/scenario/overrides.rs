//! `--set PATH=VALUE`: one field of a scenario replaced by a RON value, found by its path as the
//! file names it (`behavior.alpha`, `sonar.sectors`, `world.obstacles[2].radius`,
//! `current.speed`, `baselines.apf.k_rep`). The file is parsed first; the override is applied to
//! the canonical RON of what was parsed (every field present, defaults filled in), and the result
//! is parsed again, so a value is type-checked exactly as if it had been written in the file.
//!
//! Paths: fields by name, separated by `.`; sequence and tuple elements by `[i]` or `.i`; the
//! fields of an enum variant directly under the enum's field (`formation.distance` inside
//! `Triangle(distance: .., angle_deg: ..)`); `Some(..)` is looked through. A missing key of the
//! `baselines` map is created.

use std::fmt;
use std::str::FromStr;

use super::raw::RawScenario;

/// One `PATH=VALUE`, as the user gave it.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct Override {
    /// The field's path (`behavior.alpha`).
    pub path: String,
    /// The new value, RON text (`0.8`, `Some(50.0)`, `Constant(speed: 0.3, direction_deg: 90.0)`).
    pub value: String,
}

impl Override {
    /// An override of `path` with the RON text `value`.
    pub fn new(path: impl Into<String>, value: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            value: value.into(),
        }
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.path, self.value)
    }
}

impl FromStr for Override {
    type Err = OverrideError;

    /// Parses `PATH=VALUE` (the first `=` separates them; spaces around either are dropped).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let Some((path, value)) = s.split_once('=') else {
            return Err(OverrideError {
                path: s.trim().to_string(),
                value: String::new(),
                reason: "expected PATH=VALUE, e.g. behavior.alpha=0.8".to_string(),
            });
        };
        let (path, value) = (path.trim(), value.trim());
        let err = |reason: &str| OverrideError {
            path: path.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        };
        if path.is_empty() {
            return Err(err("the path is empty"));
        }
        if value.is_empty() {
            return Err(err("the value is empty"));
        }
        parse_path(path).map_err(|reason| err(&reason))?;
        Ok(Self::new(path, value))
    }
}

/// Why an override could not be applied: which path, which value, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("--set {path}={value}: {reason}")]
pub struct OverrideError {
    /// The path as given.
    pub path: String,
    /// The value as given.
    pub value: String,
    /// What is wrong.
    pub reason: String,
}

/// The canonical RON of a parsed scenario: compact, every field written, the form overrides are
/// applied to and the scenario hash is taken of.
pub fn canonical_ron(raw: &RawScenario) -> String {
    // Serialising plain data with finite nesting cannot fail; an error here is a bug in a type's
    // Serialize, reported in the text rather than by a panic.
    ron::ser::to_string(raw).unwrap_or_else(|e| format!("<unserialisable scenario: {e}>"))
}

/// `raw` with `o` applied, type-checked as the file would be.
pub fn apply(raw: &RawScenario, o: &Override) -> Result<RawScenario, OverrideError> {
    let err = |reason: String| OverrideError {
        path: o.path.clone(),
        value: o.value.clone(),
        reason,
    };
    // One RON value, nothing after it (so a value cannot smuggle in other fields).
    ron::from_str::<Box<ron::value::RawValue>>(&o.value)
        .map_err(|e| err(format!("not a RON value: {}", e.code)))?;
    let path = parse_path(&o.path).map_err(err)?;
    let mut text = canonical_ron(raw);
    let (spliced, old) = loop {
        let tree = Parser::new(&text)
            .value()
            .map_err(|e| err(format!("internal: {e}")))?;
        match splice(&text, &tree, &path, &o.value) {
            Ok(done) => break done,
            Err(Unspliced::Written(with_default)) => text = with_default,
            Err(Unspliced::Error(reason)) => return Err(err(reason)),
        }
    };
    ron::from_str::<RawScenario>(&spliced)
        .map(super::raw::with_wide_numbers)
        .map_err(|e| {
            let whole = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
            match old {
                Some(old) if whole(&old) && !whole(&o.value) => {
                    err(format!("a whole number >= 0 is expected (it was {old})"))
                }
                Some(old) => err(format!(
                    "{} (it was `{old}`)",
                    super::in_the_file_s_words(&e.code.to_string())
                )),
                None => err(super::in_the_file_s_words(&e.code.to_string())),
            }
        })
}

/// `raw` with every override applied in order.
pub fn apply_all(raw: RawScenario, overrides: &[Override]) -> Result<RawScenario, OverrideError> {
    overrides.iter().try_fold(raw, |raw, o| apply(&raw, o))
}

/// Fields the canonical text leaves out while they hold their default (so that adding them kept
/// the hashes of the scenarios without them), as `(path of the section, field)`; the top level's
/// path is empty.
const OMITTED_WHEN_DEFAULT: &[(&str, &str)] = &[
    ("world", "generator"),
    ("", "faults"),
    ("", "navigation"),
    ("comms", "jitter_s"),
    ("comms", "burst_length"),
];

/// The canonical text of the default of a field the canonical text leaves out while it holds it.
fn omitted_default(section: &str, field: &str) -> Option<String> {
    // A vehicle's own navigation, sonar and modem, `None` unless given.
    if matches!(field, "navigation" | "sonar" | "comms") && section.starts_with("vehicles[") {
        return Some("None".to_string());
    }
    OMITTED_WHEN_DEFAULT
        .iter()
        .any(|&(s, f)| s == section && f == field)
        .then(|| match field {
            "generator" | "burst_length" => "None".to_string(),
            "faults" => "[]".to_string(),
            "jitter_s" => "0.0".to_string(),
            _ => ron::ser::to_string(&super::raw::RawNavigation::default())
                .unwrap_or_else(|_| "()".to_string()),
        })
}

/// Why a splice did not give the text: an error, or a section left out at its default that had
/// to be written first (the text with it, to splice into again).
enum Unspliced {
    Error(String),
    Written(String),
}

impl From<String> for Unspliced {
    fn from(reason: String) -> Self {
        Self::Error(reason)
    }
}

/// One step of a path.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Field(String),
    Index(usize),
}

impl fmt::Display for Step {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Step::Field(name) => write!(f, ".{name}"),
            Step::Index(i) => write!(f, "[{i}]"),
        }
    }
}

fn parse_path(path: &str) -> Result<Vec<Step>, String> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() && (rest.is_empty() || steps.is_empty()) {
            return Err(format!("`{path}` has an empty step"));
        }
        if !name.is_empty() {
            if let Ok(i) = name.parse::<usize>() {
                steps.push(Step::Index(i));
            } else if name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                steps.push(Step::Field(name.to_string()));
            } else {
                return Err(format!("`{name}` is not a field name"));
            }
        }
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| format!("`{part}`: `[` without `]`"))?;
            let index = rest[1..close]
                .trim()
                .parse::<usize>()
                .map_err(|_| format!("`{}` is not an index", &rest[..=close]))?;
            steps.push(Step::Index(index));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(format!("`{part}`: unexpected `{rest}`"));
            }
        }
    }
    Ok(steps)
}

/// A byte range of the canonical text.
type Span = (usize, usize);

/// The structure of a RON value, with the spans needed to replace any part of it.
#[derive(Debug)]
enum Node {
    /// A number, string, character, unit variant, `None`, `true`...: nothing inside.
    Leaf { span: Span, text: String },
    /// `Name(a: .., b: ..)` or `(a: .., b: ..)`: named fields.
    Struct {
        name: Option<String>,
        span: Span,
        fields: Vec<(String, Node)>,
    },
    /// `Name(.., ..)`, `(.., ..)`, `Some(..)`: positional elements.
    Tuple {
        name: Option<String>,
        span: Span,
        items: Vec<Node>,
    },
    /// `[.., ..]`.
    Seq { span: Span, items: Vec<Node> },
    /// `{"k": .., ..}`; `close` is the position of the `}`.
    Map {
        span: Span,
        close: usize,
        entries: Vec<(String, Node)>,
    },
}

impl Node {
    fn span(&self) -> Span {
        match self {
            Node::Leaf { span, .. }
            | Node::Struct { span, .. }
            | Node::Tuple { span, .. }
            | Node::Seq { span, .. }
            | Node::Map { span, .. } => *span,
        }
    }

    /// How the node is described in an error.
    fn describe(&self) -> String {
        match self {
            Node::Leaf { text, .. } => format!("the value `{text}`"),
            Node::Struct { name: Some(n), .. } => format!("`{n}(..)`"),
            Node::Struct { name: None, .. } => "a section".to_string(),
            Node::Tuple { name: Some(n), .. } => format!("`{n}(..)`"),
            Node::Tuple {
                name: None, items, ..
            } => format!("a {}-tuple", items.len()),
            Node::Seq { items, .. } => format!("a list of {}", items.len()),
            Node::Map { .. } => "a table".to_string(),
        }
    }
}

/// Replaces the node at `path` in `text` (whose tree is `root`) with `value`; also returns the
/// text it replaced (none for a new key).
fn splice(
    text: &str,
    root: &Node,
    path: &[Step],
    value: &str,
) -> Result<(String, Option<String>), Unspliced> {
    let mut node = root;
    let mut at = String::new();
    for (k, step) in path.iter().enumerate() {
        // `Some(x)` is looked through.
        if let Node::Tuple {
            name: Some(n),
            items,
            ..
        } = node
            && n == "Some"
            && items.len() == 1
        {
            node = &items[0];
        }
        let here = if at.is_empty() {
            "the scenario".to_string()
        } else {
            format!("`{at}`")
        };
        node = match (node, step) {
            (Node::Struct { fields, span, .. }, Step::Field(f)) => {
                match fields.iter().find(|(name, _)| name == f) {
                    Some((_, child)) => child,
                    None if let Some(default) = omitted_default(&at, f) => {
                        let whole = format!("{}{}{f}", at, if at.is_empty() { "" } else { "." });
                        let close = span.1 - 1;
                        let comma = if fields.is_empty() { "" } else { "," };
                        let with =
                            |v: &str| format!("{}{comma}{f}:{v}{}", &text[..close], &text[close..]);
                        if k + 1 < path.len() {
                            // A section is written out at its default to go into it; an
                            // option or a list must be given whole.
                            if default.starts_with('(') {
                                return Err(Unspliced::Written(with(&default)));
                            }
                            return Err(format!(
                                "`{whole}` is {default}: give it whole first (e.g. --set \
                                 {whole}={})",
                                if default == "None" {
                                    "Some(..)"
                                } else {
                                    "[..]"
                                }
                            )
                            .into());
                        }
                        // The field is left out of the canonical text at its default: add it.
                        return Ok((with(value), Some(default)));
                    }
                    None => {
                        let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
                        return Err(format!(
                            "{here} has no field `{f}`; it has: {}",
                            names.join(", ")
                        )
                        .into());
                    }
                }
            }
            (Node::Tuple { items, .. } | Node::Seq { items, .. }, Step::Index(i)) => {
                match items.get(*i) {
                    Some(child) => child,
                    None => {
                        return Err(format!(
                            "{here} has {} elements; index {i} is out of range",
                            items.len()
                        )
                        .into());
                    }
                }
            }
            (Node::Map { close, entries, .. }, Step::Field(f)) => {
                match entries.iter().find(|(key, _)| key == f) {
                    Some((_, child)) => child,
                    None => {
                        // A new key: a table holding the rest of the path.
                        let mut inner = value.to_string();
                        for step in path[k + 1..].iter().rev() {
                            match step {
                                Step::Field(name) => inner = format!("{{{name:?}:{inner}}}"),
                                Step::Index(_) => {
                                    return Err(
                                        format!("{here} has no key `{f}` to index into").into()
                                    );
                                }
                            }
                        }
                        let comma = if entries.is_empty() { "" } else { "," };
                        return Ok((
                            format!("{}{comma}{f:?}:{inner}{}", &text[..*close], &text[*close..]),
                            None,
                        ));
                    }
                }
            }
            (Node::Leaf { text: t, .. }, _) if t == "None" || t == "r#None" => {
                return Err(format!(
                    "{here} is None: give it whole first (e.g. --set {at}=Some(..))"
                )
                .into());
            }
            (other, Step::Field(f)) => {
                return Err(
                    format!("{here} is {} and has no field `{f}`", other.describe()).into(),
                );
            }
            (other, Step::Index(i)) => {
                return Err(
                    format!("{here} is {} and has no element [{i}]", other.describe()).into(),
                );
            }
        };
        at.push_str(&step.to_string());
        if at.starts_with('.') {
            at.remove(0);
        }
    }
    let (start, end) = node.span();
    Ok((
        format!("{}{value}{}", &text[..start], &text[end..]),
        Some(text[start..end].to_string()),
    ))
}

/// A small parser of compact RON, as `ron::ser::to_string` writes it, that keeps spans.
struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str) -> Self {
        Self {
            text,
            bytes: text.as_bytes(),
            pos: 0,
        }
    }

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn skip_ws(&mut self) {
        while self.peek().is_some_and(|b| b.is_ascii_whitespace()) {
            self.pos += 1;
        }
    }

    fn expect(&mut self, b: u8) -> Result<(), String> {
        self.skip_ws();
        if self.peek() == Some(b) {
            self.pos += 1;
            Ok(())
        } else {
            Err(format!("expected `{}` at byte {}", b as char, self.pos))
        }
    }

    fn ident(&mut self) -> Option<String> {
        let start = self.pos;
        if self.text[self.pos..].starts_with("r#") {
            self.pos += 2;
        }
        let body = self.pos;
        while self
            .peek()
            .is_some_and(|b| b.is_ascii_alphanumeric() || b == b'_')
        {
            self.pos += 1;
        }
        if self.pos == body || self.bytes[body].is_ascii_digit() {
            self.pos = start;
            None
        } else {
            Some(self.text[start..self.pos].to_string())
        }
    }

    fn quoted(&mut self, quote: u8) -> Result<String, String> {
        let start = self.pos;
        self.pos += 1;
        while let Some(b) = self.peek() {
            self.pos += 1;
            if b == b'\\' {
                self.pos += 1;
            } else if b == quote {
                return Ok(self.text[start..self.pos].to_string());
            }
        }
        Err(format!("unterminated quote from byte {start}"))
    }

    fn value(&mut self) -> Result<Node, String> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            None => Err("unexpected end".to_string()),
            Some(b'"') | Some(b'\'') => {
                let quote = self.bytes[self.pos];
                let text = self.quoted(quote)?;
                Ok(Node::Leaf {
                    span: (start, self.pos),
                    text,
                })
            }
            Some(b'[') => {
                self.pos += 1;
                let items = self.list(b']', |p| p.value())?;
                Ok(Node::Seq {
                    span: (start, self.pos),
                    items,
                })
            }
            Some(b'{') => {
                self.pos += 1;
                let mut entries = Vec::new();
                loop {
                    self.skip_ws();
                    if self.peek() == Some(b'}') {
                        break;
                    }
                    let key = match self.value()? {
                        Node::Leaf { text, .. } => text.trim_matches('"').to_string(),
                        other => return Err(format!("a map key must be plain: {other:?}")),
                    };
                    self.expect(b':')?;
                    entries.push((key, self.value()?));
                    self.skip_ws();
                    if self.peek() == Some(b',') {
                        self.pos += 1;
                    }
                }
                let close = self.pos;
                self.pos += 1;
                Ok(Node::Map {
                    span: (start, self.pos),
                    close,
                    entries,
                })
            }
            Some(b'(') => self.parens(start, None),
            Some(_) => {
                if let Some(name) = self.ident() {
                    self.skip_ws();
                    if self.peek() == Some(b'(') {
                        return self.parens(start, Some(name));
                    }
                    return Ok(Node::Leaf {
                        span: (start, self.pos),
                        text: name,
                    });
                }
                // A number (or anything else up to the next delimiter).
                while self.peek().is_some_and(|b| {
                    !matches!(b, b',' | b')' | b']' | b'}' | b':') && !b.is_ascii_whitespace()
                }) {
                    self.pos += 1;
                }
                if self.pos == start {
                    return Err(format!(
                        "unexpected `{}` at byte {start}",
                        self.bytes[start] as char
                    ));
                }
                Ok(Node::Leaf {
                    span: (start, self.pos),
                    text: self.text[start..self.pos].to_string(),
                })
            }
        }
    }

    /// After `(`: named fields (`a: ..`) or positional elements.
    fn parens(&mut self, start: usize, name: Option<String>) -> Result<Node, String> {
        self.expect(b'(')?;
        self.skip_ws();
        // Named when the first element is `ident :` (but not `ident(` or a plain value).
        let save = self.pos;
        let named = match self.ident() {
            Some(_) => {
                self.skip_ws();
                self.peek() == Some(b':')
            }
            None => false,
        };
        self.pos = save;
        if named {
            let fields = self.list(b')', |p| {
                p.skip_ws();
                let field = p
                    .ident()
                    .ok_or_else(|| format!("expected a field name at byte {}", p.pos))?;
                p.expect(b':')?;
                Ok((field.trim_start_matches("r#").to_string(), p.value()?))
            })?;
            Ok(Node::Struct {
                name,
                span: (start, self.pos),
                fields,
            })
        } else {
            let items = self.list(b')', |p| p.value())?;
            Ok(Node::Tuple {
                name,
                span: (start, self.pos),
                items,
            })
        }
    }

    /// Comma-separated elements up to and including `close` (already past the opening).
    fn list<T>(
        &mut self,
        close: u8,
        mut element: impl FnMut(&mut Self) -> Result<T, String>,
    ) -> Result<Vec<T>, String> {
        let mut items = Vec::new();
        loop {
            self.skip_ws();
            if self.peek() == Some(close) {
                self.pos += 1;
                return Ok(items);
            }
            items.push(element(self)?);
            self.skip_ws();
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b) if b == close => {}
                _ => {
                    return Err(format!(
                        "expected `,` or `{}` at byte {}",
                        close as char, self.pos
                    ));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_into_steps() {
        assert_eq!(
            parse_path("world.obstacles[2].radius").unwrap(),
            vec![
                Step::Field("world".into()),
                Step::Field("obstacles".into()),
                Step::Index(2),
                Step::Field("radius".into()),
            ]
        );
        assert_eq!(
            parse_path("goal.0").unwrap(),
            vec![Step::Field("goal".into()), Step::Index(0)]
        );
        assert!(parse_path("a..b").is_err());
        assert!(parse_path("a[x]").is_err());
        assert!(parse_path("a[1").is_err());
        assert!(parse_path("[1]").is_err());
    }

    #[test]
    fn the_parser_keeps_spans() {
        let text = "(a:1.5,b:Some((2,3)),c:[X(r:1)],d:{\"k\":(z:2)},e:r#None)";
        let root = Parser::new(text).value().unwrap();
        let Node::Struct { fields, .. } = &root else {
            panic!("{root:?}")
        };
        let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["a", "b", "c", "d", "e"]);
        let (s, e) = fields[0].1.span();
        assert_eq!(&text[s..e], "1.5");
        let (s, e) = fields[3].1.span();
        assert_eq!(&text[s..e], "{\"k\":(z:2)}");
    }
}
