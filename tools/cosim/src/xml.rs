//! A minimal element tree over quick-xml, keyed by local names (namespace prefixes stripped), so
//! that SSP files written with any prefixes read the same. Each element keeps its byte span in
//! the text and its namespace declarations, so that a writer can replace one element and leave
//! the rest of the document (comments, layout) as it was.

use quick_xml::events::{BytesStart, Event};

#[derive(Clone, Debug, Default)]
pub struct Element {
    /// Local name (prefix stripped).
    pub name: String,
    /// Attributes by local name, in document order.
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// 1-based line of the start tag.
    pub line: usize,
    /// The name as written (with its prefix).
    pub qname: String,
    /// `xmlns` declarations on this element: (prefix, URI), prefix "" for the default namespace.
    pub ns: Vec<(String, String)>,
    /// Byte offset of the start tag's `<`.
    pub start: usize,
    /// Byte offset just after the start tag's `>` (for an empty element `<a/>`: after `/>`).
    pub open_end: usize,
    /// Byte offset just after the element's end tag (for an empty element: `open_end`).
    pub end: usize,
}

impl Element {
    #[must_use]
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    #[must_use]
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Written as `<a/>`.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.open_end == self.end
    }

    /// The prefix this element declares for namespace `uri` (`Some("")` for the default one).
    #[must_use]
    pub fn prefix_of(&self, uri: &str) -> Option<&str> {
        self.ns
            .iter()
            .find(|(_, u)| u == uri)
            .map(|(p, _)| p.as_str())
    }
}

fn local(s: &str) -> String {
    match s.rfind(':') {
        Some(i) => s[i + 1..].to_string(),
        None => s.to_string(),
    }
}

fn start(e: &BytesStart, line: usize, at: usize) -> Result<Element, String> {
    let mut attrs = Vec::new();
    let mut ns = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| format!("malformed attribute: {err}"))?;
        let raw: &str = a.key.as_ref();
        let v = a
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| format!("malformed attribute value: {err}"))?;
        if raw == "xmlns" {
            ns.push((String::new(), v.into_owned()));
        } else if let Some(p) = raw.strip_prefix("xmlns:") {
            ns.push((p.to_string(), v.into_owned()));
        } else {
            attrs.push((local(a.key.as_ref()), v.into_owned()));
        }
    }
    let qname = e.name().as_ref().to_string();
    Ok(Element {
        name: local(e.name().as_ref()),
        attrs,
        children: Vec::new(),
        line,
        qname,
        ns,
        start: at,
        open_end: at,
        end: at,
    })
}

fn line_of(text: &str, pos: usize) -> usize {
    text.as_bytes()[..pos.min(text.len())]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}

/// An element from its start tag, which spans `at` .. `open_end` in `text`.
fn open(e: &BytesStart, text: &str, at: usize, open_end: usize) -> Result<Element, String> {
    let line = line_of(text, at);
    let mut el = start(e, line, at).map_err(|m| format!("line {line}: {m}"))?;
    el.open_end = open_end;
    Ok(el)
}

/// A complete element: a child of the one still open, else the root (there is one).
fn close(stack: &mut [Element], root: &mut Option<Element>, el: Element) -> Result<(), String> {
    match stack.last_mut() {
        Some(p) => p.children.push(el),
        None if root.is_some() => return Err("more than one root element".into()),
        None => *root = Some(el),
    }
    Ok(())
}

/// Parses a document into its root element. The error is the problem text (with the line).
pub fn parse(text: &str) -> Result<Element, String> {
    let mut reader = quick_xml::Reader::from_str(text);
    // Well-formedness as other SSP tools (libxml2) see it: `--` inside a comment is an error.
    reader.config_mut().check_comments = true;
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let pos = reader.buffer_position() as usize;
        let ev = reader.read_event().map_err(|e| {
            format!(
                "malformed XML at line {}: {e}",
                line_of(text, reader.buffer_position() as usize)
            )
        })?;
        match ev {
            Event::Start(e) => {
                stack.push(open(&e, text, pos, reader.buffer_position() as usize)?);
            }
            Event::Empty(e) => {
                let mut el = open(&e, text, pos, reader.buffer_position() as usize)?;
                el.end = el.open_end;
                close(&mut stack, &mut root, el)?;
            }
            Event::End(_) => {
                let mut el = stack.pop().ok_or("unbalanced end tag")?;
                el.end = reader.buffer_position() as usize;
                close(&mut stack, &mut root, el)?;
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !stack.is_empty() {
        return Err(format!(
            "malformed XML: element <{}> is not closed",
            stack.last().map(|e| e.name.as_str()).unwrap_or("?")
        ));
    }
    root.ok_or_else(|| "the document has no root element".to_string())
}
