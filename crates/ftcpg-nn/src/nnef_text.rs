//! The text of an NNEF `graph.nnef`: flat graphs of assignments, as our writer and tract's
//! write them. Fragments and extensions are skipped; the body is read, not yet checked.

/// An argument or a literal.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value {
    Number(f64),
    Bool(bool),
    Text(String),
    /// A name bound earlier in the graph.
    Name(String),
    Array(Vec<Value>),
}

/// `target = op<type>(args, name = value, …);` or `target = literal;`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Assignment {
    pub target: String,
    /// `None` for a literal or a plain name.
    pub op: Option<String>,
    pub args: Vec<Value>,
    pub named: Vec<(String, Value)>,
}

impl Assignment {
    pub fn attribute(&self, name: &str) -> Option<&Value> {
        self.named.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GraphText {
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub body: Vec<Assignment>,
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Word(String),
    Number(f64),
    Text(String),
    Arrow,
    Mark(char),
}

fn tokens(text: &str) -> Result<Vec<Token>, String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        if c.is_whitespace() {
            i += 1;
        } else if c == '#' {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '-' && chars.get(i + 1) == Some(&'>') {
            out.push(Token::Arrow);
            i += 2;
        } else if c.is_ascii_digit()
            || (c == '-' || c == '.')
                && chars
                    .get(i + 1)
                    .is_some_and(|d| d.is_ascii_digit() || *d == '.')
        {
            i += 1;
            while i < chars.len()
                && (chars[i].is_ascii_alphanumeric()
                    || chars[i] == '.'
                    || (matches!(chars[i], '+' | '-') && matches!(chars[i - 1], 'e' | 'E')))
            {
                i += 1;
            }
            let s: String = chars[start..i].iter().collect();
            out.push(Token::Number(
                s.parse().map_err(|_| format!("bad number `{s}`"))?,
            ));
        } else if c.is_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push(Token::Word(chars[start..i].iter().collect()));
        } else if c == '\'' || c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != c {
                i += 1;
            }
            if i == chars.len() {
                return Err("unterminated string".into());
            }
            out.push(Token::Text(chars[start + 1..i].iter().collect()));
            i += 1;
        } else if "()[]{},=;<>:".contains(c) {
            out.push(Token::Mark(c));
            i += 1;
        } else {
            return Err(format!("unexpected character `{c}`"));
        }
    }
    Ok(out)
}

struct Parser {
    tokens: Vec<Token>,
    at: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at)
    }

    fn next(&mut self) -> Result<Token, String> {
        let t = self
            .tokens
            .get(self.at)
            .cloned()
            .ok_or("the graph text ends early")?;
        self.at += 1;
        Ok(t)
    }

    fn expect(&mut self, mark: char) -> Result<(), String> {
        match self.next()? {
            Token::Mark(m) if m == mark => Ok(()),
            t => Err(format!("expected `{mark}`, found {t:?}")),
        }
    }

    fn eat(&mut self, mark: char) -> bool {
        let hit = self.peek() == Some(&Token::Mark(mark));
        self.at += usize::from(hit);
        hit
    }

    fn word(&mut self) -> Result<String, String> {
        match self.next()? {
            Token::Word(w) => Ok(w),
            t => Err(format!("expected a name, found {t:?}")),
        }
    }

    fn skip_past(&mut self, mark: char) -> Result<(), String> {
        while self.next()? != Token::Mark(mark) {}
        Ok(())
    }

    /// Skips a fragment declaration up to the end of its body.
    fn skip_fragment(&mut self) -> Result<(), String> {
        loop {
            match self.next()? {
                Token::Mark(';') => return Ok(()),
                Token::Mark('{') => break,
                _ => {}
            }
        }
        let mut depth = 1;
        while depth > 0 {
            match self.next()? {
                Token::Mark('{') => depth += 1,
                Token::Mark('}') => depth -= 1,
                _ => {}
            }
        }
        Ok(())
    }

    fn names(&mut self) -> Result<Vec<String>, String> {
        self.expect('(')?;
        let mut names = Vec::new();
        while !self.eat(')') {
            names.push(self.word()?);
            self.eat(',');
        }
        Ok(names)
    }

    fn value(&mut self) -> Result<Value, String> {
        match self.next()? {
            Token::Number(v) => Ok(Value::Number(v)),
            Token::Text(s) => Ok(Value::Text(s)),
            Token::Word(w) if w == "true" || w == "false" => Ok(Value::Bool(w == "true")),
            Token::Word(w) => Ok(Value::Name(w)),
            Token::Mark('[') => {
                let mut items = Vec::new();
                while !self.eat(']') {
                    items.push(self.value()?);
                    self.eat(',');
                }
                Ok(Value::Array(items))
            }
            t => Err(format!("expected a value, found {t:?}")),
        }
    }

    fn assignment(&mut self) -> Result<Assignment, String> {
        let target = self.word()?;
        self.expect('=')?;
        let call = matches!(self.peek(), Some(Token::Word(_)))
            && matches!(self.tokens.get(self.at + 1), Some(Token::Mark('(' | '<')));
        let mut a = Assignment {
            target,
            op: None,
            args: Vec::new(),
            named: Vec::new(),
        };
        if !call {
            a.args.push(self.value()?);
            self.expect(';')?;
            return Ok(a);
        }
        a.op = Some(self.word()?);
        if self.eat('<') {
            self.skip_past('>')?;
        }
        self.expect('(')?;
        while !self.eat(')') {
            let named = matches!(self.peek(), Some(Token::Word(_)))
                && self.tokens.get(self.at + 1) == Some(&Token::Mark('='));
            if named {
                let name = self.word()?;
                self.expect('=')?;
                a.named.push((name, self.value()?));
            } else {
                a.args.push(self.value()?);
            }
            self.eat(',');
        }
        self.expect(';')?;
        Ok(a)
    }
}

/// Reads the graph declaration and body of a `graph.nnef`.
pub(crate) fn parse(text: &str) -> Result<GraphText, String> {
    let mut p = Parser {
        tokens: tokens(text)?,
        at: 0,
    };
    while let Some(t) = p.peek().cloned() {
        match t {
            Token::Word(w) if w == "version" || w == "extension" => p.skip_past(';')?,
            Token::Word(w) if w == "fragment" => p.skip_fragment()?,
            Token::Word(w) if w == "graph" => {
                p.next()?;
                p.word()?;
                let inputs = p.names()?;
                if p.next()? != Token::Arrow {
                    return Err("expected `->` after the graph's inputs".into());
                }
                let outputs = p.names()?;
                p.expect('{')?;
                let mut body = Vec::new();
                while !p.eat('}') {
                    body.push(p.assignment()?);
                }
                return Ok(GraphText {
                    inputs,
                    outputs,
                    body,
                });
            }
            t => return Err(format!("unexpected {t:?} outside the graph")),
        }
    }
    Err("the text has no graph".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_graph_with_fragments_literals_and_attributes() {
        let text = "version 1.0;\nextension tract_registry tract_core;\n\
            fragment f(\n) -> (p: (string, tensor<scalar>)[])\n{ p = [(\"a\", g(8, to = \"i64\"))]; }\n\
            graph network( input ) -> ( output )\n{\n\
            input = external<scalar>(shape = [1, 3]); # a comment\n\
            w = variable<scalar>(shape = [2, 3], label = 'w');\n\
            lo = [[-5.0]];\n\
            output = matmul(input, w, transposeA = false, transposeB = true);\n}\n";
        let g = parse(text).unwrap();
        assert_eq!(
            (g.inputs.as_slice(), g.outputs.as_slice()),
            (&["input".to_owned()][..], &["output".to_owned()][..])
        );
        assert_eq!(g.body.len(), 4);
        assert_eq!(g.body[1].attribute("label"), Some(&Value::Text("w".into())));
        assert_eq!(
            g.body[2].args[0],
            Value::Array(vec![Value::Array(vec![Value::Number(-5.0)])])
        );
        assert_eq!(g.body[3].attribute("transposeB"), Some(&Value::Bool(true)));
        assert_eq!(
            g.body[3].args,
            [Value::Name("input".into()), Value::Name("w".into())]
        );
    }

    #[test]
    fn broken_text_is_an_error() {
        assert!(parse("graph g(a) -> (b) { b = relu(a) }").is_err());
        assert!(parse("version 1.0;").is_err());
        assert!(parse("graph g(a) -> (b) { b = 'open; }").is_err());
        assert!(parse("graph g(a) -> (b) { b = relu(a); ").is_err());
    }
}
