//! An XML document as a small tree (quick-xml's events gathered), for the WITSML reader:
//! element local names (the namespace prefix dropped), attributes, text.

use crate::base::error::Parameter;
use crate::{Error, Result};
use quick_xml::events::{BytesStart, Event};

/// One element: its local name, attributes (local names), text and children.
#[derive(Debug, Clone, Default)]
pub(super) struct Node {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub text: String,
    pub children: Vec<Node>,
}

impl Node {
    /// The first child named `name`.
    pub fn child(&self, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == name)
    }
    /// Every child named `name`.
    pub fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }
}

fn not_xml(reason: impl std::fmt::Display) -> Error {
    Error::input(Parameter::Survey, format!("WITSML: not XML: {reason}"))
}

fn open(e: &BytesStart) -> Result<Node> {
    let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(not_xml)?;
        let key = String::from_utf8_lossy(a.key.local_name().as_ref()).into_owned();
        attrs.push((key, a.unescape_value().map_err(not_xml)?.into_owned()));
    }
    Ok(Node { name, attrs, ..Node::default() })
}

/// The document's root element, or why the text is not XML.
pub(super) fn parse(text: &str) -> Result<Node> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Node> = Vec::new();
    let mut root: Option<Node> = None;
    loop {
        let at = reader.buffer_position();
        let event = reader.read_event().map_err(|e| not_xml(format!("{e} (byte {at})")))?;
        let done = match event {
            Event::Start(e) => {
                stack.push(open(&e)?);
                None
            }
            Event::Empty(e) => Some(open(&e)?),
            Event::End(_) => stack.pop(),
            Event::Text(t) => {
                if let Some(top) = stack.last_mut() {
                    top.text += &t.unescape().map_err(not_xml)?;
                }
                None
            }
            Event::CData(t) => {
                if let Some(top) = stack.last_mut() {
                    top.text += &String::from_utf8_lossy(&t);
                }
                None
            }
            Event::Eof => break,
            _ => None, // declaration, comments, processing instructions
        };
        if let Some(node) = done {
            match stack.last_mut() {
                Some(parent) => parent.children.push(node),
                None if root.is_none() => root = Some(node),
                None => return Err(not_xml("more than one root element")),
            }
        }
    }
    if let Some(open) = stack.last() {
        return Err(not_xml(format!("<{}> is not closed", open.name)));
    }
    root.ok_or_else(|| not_xml("no element"))
}
