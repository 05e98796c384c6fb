//! A small read-only XML element tree (quick-xml underneath) with line numbers, for formats read
//! by navigating elements (OpenSim's .osim). Comments and processing instructions are dropped.

use quick_xml::events::Event;

#[derive(Clone, Debug, Default)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    /// Concatenated text content (trimmed).
    pub text: String,
    pub children: Vec<Element>,
    /// 1-based line of the opening tag.
    pub line: usize,
}

/// Where and why the XML could not be read.
#[derive(Clone, Debug)]
pub struct XmlSyntaxError {
    pub line: usize,
    pub message: String,
}

impl Element {
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// The elements under `<objects>` of a set element (`<BodySet><objects>…`).
    pub fn objects(&self) -> &[Element] {
        self.child("objects").map_or(&[], |o| o.children.as_slice())
    }
}

/// Parses the whole document and returns its root element.
pub fn parse(text: &str) -> Result<Element, XmlSyntaxError> {
    let mut reader = quick_xml::Reader::from_str(text);
    let lines = LineIndex::new(text);
    let line_of = |offset: u64| lines.line(offset);
    let mut stack: Vec<Element> = vec![Element { name: "#document".into(), ..Default::default() }];
    let open = |e: &quick_xml::events::BytesStart, line: usize| -> Result<Element, XmlSyntaxError> {
        let mut attrs = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| XmlSyntaxError { line, message: err.to_string() })?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = a.unescape_value().map_err(|err| XmlSyntaxError { line, message: err.to_string() })?.into_owned();
            attrs.push((key, value));
        }
        Ok(Element { name: String::from_utf8_lossy(e.name().as_ref()).into_owned(), attrs, line, ..Default::default() })
    };
    loop {
        let start = reader.buffer_position();
        let event = reader.read_event().map_err(|e| XmlSyntaxError { line: line_of(reader.error_position()), message: e.to_string() })?;
        let line = line_of(start);
        match event {
            Event::Start(e) => {
                let el = open(&e, line)?;
                stack.push(el);
            }
            Event::Empty(e) => {
                let el = open(&e, line)?;
                if let Some(parent) = stack.last_mut() {
                    parent.children.push(el);
                }
            }
            Event::End(_) => {
                let mut done = stack.pop().ok_or(XmlSyntaxError { line, message: "unbalanced closing tag".into() })?;
                done.text = done.text.trim().to_string();
                match stack.last_mut() {
                    Some(parent) => parent.children.push(done),
                    None => return Err(XmlSyntaxError { line, message: "unbalanced closing tag".into() }),
                }
            }
            Event::Text(t) => {
                let s = t.decode().map_err(|e| XmlSyntaxError { line, message: e.to_string() })?;
                if let Some(cur) = stack.last_mut() {
                    cur.text.push_str(&s);
                }
            }
            Event::CData(t) => {
                if let Some(cur) = stack.last_mut() {
                    cur.text.push_str(&String::from_utf8_lossy(&t));
                }
            }
            Event::GeneralRef(r) => {
                let name = String::from_utf8_lossy(&r).into_owned();
                let ch = match name.as_str() {
                    "lt" => "<",
                    "gt" => ">",
                    "amp" => "&",
                    "quot" => "\"",
                    "apos" => "'",
                    _ => "",
                };
                if let Some(cur) = stack.last_mut() {
                    cur.text.push_str(ch);
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if stack.len() != 1 {
        let el = stack.last().map(|e| (e.name.clone(), e.line)).unwrap_or_default();
        return Err(XmlSyntaxError { line: el.1, message: format!("<{}> is not closed before the end of the file", el.0) });
    }
    let mut doc = stack.pop().unwrap_or_default();
    match doc.children.len() {
        1 => Ok(doc.children.remove(0)),
        0 => Err(XmlSyntaxError { line: 1, message: "no root element".into() }),
        _ => Err(XmlSyntaxError { line: doc.children[1].line, message: "more than one root element".into() }),
    }
}

/// Byte offset → 1-based line, by binary search over the newline positions (counting from the
/// start for every element would be quadratic in a large file).
pub struct LineIndex {
    newlines: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> Self {
        Self { newlines: text.bytes().enumerate().filter(|(_, c)| *c == b'\n').map(|(i, _)| i).collect() }
    }

    pub fn line(&self, offset: u64) -> usize {
        1 + self.newlines.partition_point(|&n| n < offset as usize)
    }
}
