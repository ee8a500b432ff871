//! The name grammars a description must respect.
//!
//! Variable names follow FMI 2.0's `structured` naming convention (section 2.2.9), so tools
//! may show `q[1]`, `q[2]`, `q[3]` as one array `q`; FMI 3.0's grammar is the
//! same, and there `q` is the array itself:
//!
//! ```text
//! name        = identifier | "der(" identifier ["," unsignedInteger] ")"
//! identifier  = B-name [arrayIndices] {"." B-name [arrayIndices]}
//! B-name      = nondigit {digit | nondigit} | Q-name
//! Q-name      = "'" (Q-char | escape) {Q-char | escape} "'"
//! arrayIndices = "[" unsignedInteger {"," unsignedInteger} "]"
//! ```
//!
//! No white space is allowed outside a Q-name.

/// Why `name` is not a valid structured FMI variable name, or `Ok`.
pub fn check_structured_name(name: &str) -> Result<(), &'static str> {
    let mut cursor = Cursor {
        rest: name.as_bytes(),
    };
    if cursor.eat_str(b"der(") {
        cursor.identifier()?;
        if cursor.eat(b',') && !cursor.unsigned_integer() {
            return Err("expected the derivative order after ',' in der(...)");
        }
        if !cursor.eat(b')') {
            return Err("expected ')' to close der(...)");
        }
    } else {
        cursor.identifier()?;
    }
    if cursor.rest.is_empty() {
        Ok(())
    } else {
        Err("unexpected characters after the name (spaces, operators or an unclosed index?)")
    }
}

/// Whether `identifier` is a C identifier: FMI prefixes every exported function with the
/// modelIdentifier, and the shared library is named after it.
pub fn is_c_identifier(identifier: &str) -> bool {
    let mut bytes = identifier.bytes();
    bytes
        .next()
        .is_some_and(|first| first == b'_' || first.is_ascii_alphabetic())
        && bytes.all(|b| b == b'_' || b.is_ascii_alphanumeric())
}

struct Cursor<'a> {
    rest: &'a [u8],
}

impl Cursor<'_> {
    fn peek(&self) -> Option<u8> {
        self.rest.first().copied()
    }

    fn eat(&mut self, byte: u8) -> bool {
        if self.peek() == Some(byte) {
            self.rest = &self.rest[1..];
            true
        } else {
            false
        }
    }

    fn eat_str(&mut self, prefix: &[u8]) -> bool {
        match self.rest.strip_prefix(prefix) {
            Some(rest) => {
                self.rest = rest;
                true
            }
            None => false,
        }
    }

    fn identifier(&mut self) -> Result<(), &'static str> {
        loop {
            self.b_name()?;
            if self.eat(b'[') {
                self.array_indices()?;
            }
            if !self.eat(b'.') {
                return Ok(());
            }
        }
    }

    fn b_name(&mut self) -> Result<(), &'static str> {
        match self.peek() {
            Some(b'\'') => self.q_name(),
            Some(first) if is_nondigit(first) => {
                while self
                    .peek()
                    .is_some_and(|b| is_nondigit(b) || b.is_ascii_digit())
                {
                    self.rest = &self.rest[1..];
                }
                Ok(())
            }
            _ => Err("a name part must start with a letter, '_' or a quote"),
        }
    }

    fn q_name(&mut self) -> Result<(), &'static str> {
        self.eat(b'\'');
        let mut length = 0;
        loop {
            match self.peek() {
                Some(b'\'') if length > 0 => {
                    self.rest = &self.rest[1..];
                    return Ok(());
                }
                Some(b'\\') => {
                    self.rest = &self.rest[1..];
                    match self.peek() {
                        Some(b'\'' | b'"' | b'?' | b'\\' | b'a' | b'b' | b'f' | b'n' | b'r')
                        | Some(b't' | b'v') => self.rest = &self.rest[1..],
                        _ => return Err("invalid escape sequence in a quoted name"),
                    }
                }
                Some(b) if is_q_char(b) => self.rest = &self.rest[1..],
                Some(b'\'') => return Err("a quoted name must not be empty"),
                Some(_) => return Err("character not allowed in a quoted name"),
                None => return Err("unterminated quoted name"),
            }
            length += 1;
        }
    }

    fn array_indices(&mut self) -> Result<(), &'static str> {
        loop {
            if !self.unsigned_integer() {
                return Err("an array index must be an unsigned integer");
            }
            if self.eat(b']') {
                return Ok(());
            }
            if !self.eat(b',') {
                return Err("expected ',' or ']' in array indices");
            }
        }
    }

    fn unsigned_integer(&mut self) -> bool {
        let digits = self.rest.iter().take_while(|b| b.is_ascii_digit()).count();
        self.rest = &self.rest[digits..];
        digits > 0
    }
}

fn is_nondigit(byte: u8) -> bool {
    byte == b'_' || byte.is_ascii_alphabetic()
}

fn is_q_char(byte: u8) -> bool {
    is_nondigit(byte) || byte.is_ascii_digit() || b"!#$%&()*+,-./:;<>=?@[]^{}|~ ".contains(&byte)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_the_names_the_adapters_use_and_the_grammar_allows() {
        for name in [
            "u[1]",
            "q[3]",
            "roll",
            "heave_ref",
            "b0[2]",
            "_x",
            "a.b[1,2].c",
            "der(x)",
            "der(a.b[2],2)",
            "'quoted name [ok]'",
            "'it\\'s'",
        ] {
            assert_eq!(check_structured_name(name), Ok(()), "{name}");
        }
    }

    #[test]
    fn rejects_what_the_grammar_does_not_produce() {
        for name in [
            "", "1x", "u[]", "u[1", "u[a]", "u[-1]", "u [1]", "a..b", "a.", "x y", "q(1)", "der(x",
            "der(x,)", "''", "'open", "'bad\\q'", "roll°",
        ] {
            assert!(check_structured_name(name).is_err(), "{name:?} accepted");
        }
    }

    #[test]
    fn model_identifiers_must_be_c_identifiers() {
        assert!(is_c_identifier("PneumaticPlatform"));
        assert!(is_c_identifier("_Cascade2"));
        for bad in ["", "2Fast", "Pneumatic-Platform", "Pneumatic Platform", "Ä"] {
            assert!(!is_c_identifier(bad), "{bad:?}");
        }
    }
}
