//! A minimal XML element tree: read from text with quick-xml, written back with two-space
//! indentation. The reader and writer above it name what to look for; this module knows
//! nothing of FMI.

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

/// One element: its name, attributes in document order and child elements (text is dropped:
/// no FMI model-description element carries any).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
}

/// Nothing in a model description lies deeper than this (root, `ModelVariables`,
/// `ScalarVariable`, `Real`, ...); deeper content is skipped, so that a hostile document cannot
/// build a tree whose recursive drop overflows the stack.
const MAX_DEPTH: usize = 8;

impl Element {
    #[must_use]
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            ..Self::default()
        }
    }

    /// Adds the attribute `name="value"`.
    #[must_use]
    pub fn attr(mut self, name: &str, value: impl Into<String>) -> Self {
        self.attrs.push((name.to_string(), value.into()));
        self
    }

    /// Adds the attribute when there is a value.
    #[must_use]
    pub fn opt(self, name: &str, value: Option<impl Into<String>>) -> Self {
        match value {
            Some(v) => self.attr(name, v),
            None => self,
        }
    }

    /// Adds a child element.
    #[must_use]
    pub fn child(mut self, c: Element) -> Self {
        self.children.push(c);
        self
    }

    /// The value of the first attribute called `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The first child called `name`.
    #[must_use]
    pub fn first(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// The children called `name`, in document order.
    pub fn named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Parses a document into its root element. Errors are quick-xml's, as text.
pub(crate) fn parse(xml: &str) -> Result<Element, String> {
    let mut reader = Reader::from_str(xml);
    let mut version = XmlVersion::Implicit1_0;
    let mut open: Vec<Element> = Vec::new();
    // Depth of the elements skipped below MAX_DEPTH.
    let mut skipped = 0usize;
    loop {
        let closed = match reader.read_event().map_err(|e| e.to_string())? {
            Event::Decl(d) => {
                version = d.xml_version().map_err(|e| e.to_string())?;
                continue;
            }
            Event::Start(_) if skipped > 0 || open.len() >= MAX_DEPTH => {
                skipped += 1;
                continue;
            }
            Event::Empty(_) if skipped > 0 || open.len() >= MAX_DEPTH => continue,
            Event::End(_) if skipped > 0 => {
                skipped -= 1;
                continue;
            }
            Event::Start(s) => {
                open.push(element(&s, version)?);
                continue;
            }
            Event::Empty(s) => element(&s, version)?,
            Event::End(_) => open.pop().ok_or("end tag without a start tag")?,
            Event::Eof => {
                return Err(match open.last() {
                    Some(e) => format!("<{}> is not closed", e.name),
                    None => "document has no root element".into(),
                })
            }
            _ => continue,
        };
        match open.last_mut() {
            Some(parent) => parent.children.push(closed),
            None => return Ok(closed),
        }
    }
}

/// An element with its attributes, values unescaped and normalized as XML prescribes.
fn element(s: &BytesStart, version: XmlVersion) -> Result<Element, String> {
    let mut e = Element::new(s.name().into_inner());
    for a in s.attributes() {
        let a = a.map_err(|e| e.to_string())?;
        let value = a.normalized_value(version).map_err(|e| e.to_string())?;
        let key = a.key.into_inner().to_string();
        e.attrs.push((key, value.into_owned()));
    }
    Ok(e)
}

/// The document: XML declaration, then the root, children indented by two spaces, empty
/// elements self-closed.
#[must_use]
pub(crate) fn write(root: &Element) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    write_element(&mut out, root, 0);
    out.push('\n');
    out
}

fn write_element(out: &mut String, e: &Element, depth: usize) {
    out.push('<');
    out.push_str(&e.name);
    for (k, v) in &e.attrs {
        out.push(' ');
        out.push_str(k);
        out.push_str("=\"");
        escape_attr(out, v);
        out.push('"');
    }
    if e.children.is_empty() {
        out.push_str("/>");
        return;
    }
    out.push('>');
    for c in &e.children {
        newline(out, depth + 1);
        write_element(out, c, depth + 1);
    }
    newline(out, depth);
    out.push_str("</");
    out.push_str(&e.name);
    out.push('>');
}

fn newline(out: &mut String, depth: usize) {
    out.push('\n');
    out.push_str(&" ".repeat(2 * depth));
}

/// Escapes a double-quoted attribute value: markup characters as entities, and tab, newline
/// and carriage return as character references (a reader would normalize them to spaces).
fn escape_attr(out: &mut String, v: &str) {
    for c in v.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
}
