//! fmi2Instantiate's `fmuResourceLocation`: a URI (RFC 3986) of the FMU's `resources`
//! directory. Only `file` URIs name something on this machine; they are turned into a path
//! ending in `/`. The FMUs need no resources, so a location that cannot be used is worth a
//! warning, not a failure.

use std::fmt;

/// Why a resource location cannot be turned into a directory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ResourceLocationProblem {
    Missing,
    NotUtf8,
    NotAFileUri,
    /// `file://host/...` with a host other than `localhost`.
    RemoteHost(String),
    BadPercentEscape,
}

impl fmt::Display for ResourceLocationProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ResourceLocationProblem::Missing => f.write_str("no resource location given (NULL)"),
            ResourceLocationProblem::NotUtf8 => f.write_str("the resource location is not UTF-8"),
            ResourceLocationProblem::NotAFileUri => {
                f.write_str("the resource location is not a file:// URI")
            }
            ResourceLocationProblem::RemoteHost(host) => {
                write!(f, "the resource location names another host ({host})")
            }
            ResourceLocationProblem::BadPercentEscape => {
                f.write_str("the resource location has an invalid %-escape")
            }
        }
    }
}

/// The directory a `file` URI names, always ending in `/`. Accepts `file:///path`,
/// `file://localhost/path` and the common `file:/path`; `%XX` escapes are decoded; a
/// Windows drive path (`file:///C:/x`) loses the slash before the drive letter.
pub fn resource_directory(uri: &str) -> Result<String, ResourceLocationProblem> {
    let rest =
        strip_prefix_ignore_case(uri, "file:").ok_or(ResourceLocationProblem::NotAFileUri)?;
    let path = if let Some(authority_and_path) = rest.strip_prefix("//") {
        let (host, path) = match authority_and_path.find('/') {
            Some(slash) => authority_and_path.split_at(slash),
            None => (authority_and_path, "/"),
        };
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(ResourceLocationProblem::RemoteHost(host.to_owned()));
        }
        path
    } else if rest.starts_with('/') {
        rest
    } else {
        return Err(ResourceLocationProblem::NotAFileUri);
    };
    // A query or fragment is not part of the path.
    let path = path.split(['?', '#']).next().unwrap_or_default();
    let mut decoded = percent_decode(path)?;
    if is_windows_drive_path(&decoded) {
        decoded.remove(0);
    }
    if !decoded.ends_with('/') {
        decoded.push('/');
    }
    Ok(decoded)
}

fn strip_prefix_ignore_case<'a>(text: &'a str, prefix: &str) -> Option<&'a str> {
    let head = text.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &text[prefix.len()..])
}

/// `/C:/...` or `/c|/...`.
fn is_windows_drive_path(path: &str) -> bool {
    let bytes = path.as_bytes();
    bytes.len() >= 3
        && bytes[0] == b'/'
        && bytes[1].is_ascii_alphabetic()
        && (bytes[2] == b':' || bytes[2] == b'|')
}

fn percent_decode(text: &str) -> Result<String, ResourceLocationProblem> {
    let bytes = text.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let high = bytes.get(i + 1).and_then(|&b| hex_value(b));
            let low = bytes.get(i + 2).and_then(|&b| hex_value(b));
            match (high, low) {
                (Some(high), Some(low)) => decoded.push(high << 4 | low),
                _ => return Err(ResourceLocationProblem::BadPercentEscape),
            }
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(decoded).map_err(|_| ResourceLocationProblem::NotUtf8)
}

fn hex_value(digit: u8) -> Option<u8> {
    match digit {
        b'0'..=b'9' => Some(digit - b'0'),
        b'a'..=b'f' => Some(digit - b'a' + 10),
        b'A'..=b'F' => Some(digit - b'A' + 10),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_directories_with_a_trailing_slash() {
        let cases = [
            ("file:///tmp/fmu/resources", "/tmp/fmu/resources/"),
            ("file:///tmp/fmu/resources/", "/tmp/fmu/resources/"),
            ("file://localhost/tmp/r", "/tmp/r/"),
            ("FILE:///tmp/r", "/tmp/r/"),
            ("file:/tmp/r", "/tmp/r/"),
            ("file:///tmp/my%20fmu/r%C3%A9s", "/tmp/my fmu/rés/"),
            ("file:///C:/Users/x/resources", "C:/Users/x/resources/"),
            ("file:///tmp/r?query#frag", "/tmp/r/"),
            ("file://", "/"),
        ];
        for (uri, expected) in cases {
            assert_eq!(resource_directory(uri).as_deref(), Ok(expected), "{uri}");
        }
    }

    #[test]
    fn other_locations_are_refused_with_the_reason() {
        use ResourceLocationProblem as P;
        let cases = [
            ("http://example.org/r", P::NotAFileUri),
            ("/tmp/r", P::NotAFileUri),
            ("file:relative/path", P::NotAFileUri),
            ("", P::NotAFileUri),
            ("file://server/share", P::RemoteHost("server".into())),
            ("file:///tmp/%zz", P::BadPercentEscape),
            ("file:///tmp/%4", P::BadPercentEscape),
            ("file:///tmp/%ff", P::NotUtf8),
        ];
        for (uri, expected) in cases {
            assert_eq!(resource_directory(uri), Err(expected), "{uri}");
        }
    }
}
