//! The byte scan: the XML declaration's version and the nesting depth, checked before any XML
//! parser sees the text.

use super::{MAX_DEPTH, Pos, Source};
use crate::robot::error::Error;

/// Checks, without parsing, the XML declaration's version and that elements nest at most
/// [`MAX_DEPTH`] levels. Malformed constructs are left to the parser, which locates them.
pub(super) fn check(src: &Source<'_>) -> Result<(), Error> {
    let text = src.text;
    let bytes = text.as_bytes();
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    let offset = text.len() - body.len();
    if let Some(decl) = body.strip_prefix("<?xml")
        && decl.starts_with(|c: char| c.is_ascii_whitespace())
        && let Some(end) = decl.find("?>")
    {
        let decl = &decl[..end];
        if let Some(v) = decl.find("version") {
            let rest = decl[v + "version".len()..].trim_start();
            if let Some(rest) = rest.strip_prefix('=') {
                let rest = rest.trim_start();
                if let Some(quote) = rest.chars().next().filter(|c| *c == '"' || *c == '\'')
                    && let Some(close) = rest[1..].find(quote)
                {
                    let value = &rest[1..1 + close];
                    if value != "1.0" && value != "1.1" {
                        let at = offset + "<?xml".len() + (decl.len() - rest.len()) + 1;
                        return Err(src.invalid(
                            Pos::At(at),
                            format!(
                                "the XML declaration's version is `{value}`; XML has versions 1.0 and 1.1"
                            ),
                            Some(
                                "write <?xml version=\"1.0\"?> (or leave the declaration out)"
                                    .into(),
                            ),
                        ));
                    }
                }
            }
        }
    }
    let find = |from: usize, pattern: &[u8]| -> Option<usize> {
        bytes[from..]
            .windows(pattern.len())
            .position(|w| w == pattern)
            .map(|i| from + i + pattern.len())
    };
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(lt) = bytes[i..].iter().position(|&b| b == b'<').map(|p| i + p) {
        let rest = &bytes[lt..];
        let next = if rest.starts_with(b"<!--") {
            find(lt + 4, b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            find(lt + 9, b"]]>")
        } else if rest.starts_with(b"<?") {
            find(lt + 2, b"?>")
        } else if rest.starts_with(b"<!") {
            // A DOCTYPE: up to its `>`, past an internal subset in brackets and quoted text.
            let mut quote = None;
            let mut brackets = 0usize;
            let mut end = None;
            for (k, &b) in bytes.iter().enumerate().skip(lt + 2) {
                match (quote, b) {
                    (Some(q), _) if b == q => quote = None,
                    (Some(_), _) => {}
                    (None, b'"' | b'\'') => quote = Some(b),
                    (None, b'[') => brackets += 1,
                    (None, b']') => brackets = brackets.saturating_sub(1),
                    (None, b'>') if brackets == 0 => {
                        end = Some(k + 1);
                        break;
                    }
                    _ => {}
                }
            }
            end
        } else {
            // A start or end tag: up to its `>`, past quoted attribute values.
            let mut quote = None;
            let mut end = None;
            for (k, &b) in bytes.iter().enumerate().skip(lt + 1) {
                match (quote, b) {
                    (Some(q), _) if b == q => quote = None,
                    (Some(_), _) => {}
                    (None, b'"' | b'\'') => quote = Some(b),
                    (None, b'>') => {
                        end = Some(k + 1);
                        break;
                    }
                    _ => {}
                }
            }
            if let Some(e) = end {
                if rest.starts_with(b"</") {
                    depth = depth.saturating_sub(1);
                } else if bytes[e - 2] != b'/' {
                    depth += 1;
                    if depth > MAX_DEPTH {
                        return Err(src.invalid(
                            Pos::At(lt),
                            format!("elements nest more than {MAX_DEPTH} levels deep"),
                            Some("a URDF nests a few levels (<robot><link><inertial><mass/>); remove the extra nesting".into()),
                        ));
                    }
                }
            }
            end
        };
        match next {
            Some(n) => i = n,
            None => break,
        }
    }
    Ok(())
}
