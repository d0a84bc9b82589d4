//! Sorting an EXR file's header attributes by name, in place, so the bytes do not depend on
//! the exr crate's hash-map order.
//!
//! An EXR file starts with the magic number and a version/flags word, then the headers: each a
//! sequence of attributes `name\0 type\0 size:i32 value[size]` closed by an empty name (one 0
//! byte); a multi-part file closes the list of headers with one more 0 byte. Permuting the
//! attributes of a header leaves its length unchanged, so every offset after the headers (the
//! chunk offset tables, the chunks) stays valid.

/// The EXR magic number.
const MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];
/// Bit 12 of the version field: multi-part file.
const MULTIPART: u32 = 1 << 12;

/// Sorts the attributes of every header of `bytes` (a complete EXR file) by name.
///
/// # Errors
///
/// The byte offset at which the header layout does not parse (bad magic, a name or type
/// without its terminator, a size running past the end, a negative size, a duplicate name).
pub(super) fn sort_attributes(bytes: &mut [u8]) -> Result<(), usize> {
    if bytes.len() < 8 || bytes[..4] != MAGIC {
        return Err(0);
    }
    let flags = u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]);
    let multipart = flags & MULTIPART != 0;
    let mut at = 8;
    loop {
        let start = at;
        let mut attrs: Vec<(usize, usize, usize)> = Vec::new(); // (start, name end, end)
        loop {
            let name_end = terminator(bytes, at)?;
            if name_end == at {
                break; // the empty name closing this header
            }
            let type_end = terminator(bytes, name_end + 1)?;
            let size_at = type_end + 1;
            let size = bytes
                .get(size_at..size_at + 4)
                .map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .ok_or(size_at)?;
            let size = usize::try_from(size).map_err(|_| size_at)?;
            let end = size_at + 4 + size;
            if end > bytes.len() {
                return Err(size_at);
            }
            attrs.push((at, name_end, end));
            at = end;
        }
        let header_end = at; // the closing 0 byte
        let mut sorted = attrs.clone();
        sorted.sort_by(|a, b| bytes[a.0..a.1].cmp(&bytes[b.0..b.1]));
        if sorted
            .windows(2)
            .any(|w| bytes[w[0].0..w[0].1] == bytes[w[1].0..w[1].1])
        {
            return Err(start);
        }
        let mut out = Vec::with_capacity(header_end - start);
        for &(s, _, e) in &sorted {
            out.extend_from_slice(&bytes[s..e]);
        }
        bytes[start..header_end].copy_from_slice(&out);
        at = header_end + 1;
        if !multipart {
            return Ok(());
        }
        // A multi-part file's header list ends with an empty header (one more 0 byte).
        match bytes.get(at) {
            Some(0) => return Ok(()),
            Some(_) => {}
            None => return Err(at),
        }
    }
}

/// The index of the 0 byte ending the name that starts at `from`.
fn terminator(bytes: &[u8], from: usize) -> Result<usize, usize> {
    bytes
        .get(from..)
        .and_then(|rest| rest.iter().position(|&b| b == 0))
        .map(|i| from + i)
        .ok_or(from)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn attr(name: &str, value: &[u8]) -> Vec<u8> {
        let mut v = name.as_bytes().to_vec();
        v.extend_from_slice(b"\0int\0");
        v.extend_from_slice(&(value.len() as i32).to_le_bytes());
        v.extend_from_slice(value);
        v
    }

    #[test]
    fn sorts_each_header_and_keeps_the_rest() {
        let mut f = MAGIC.to_vec();
        f.extend_from_slice(&(2 | MULTIPART).to_le_bytes());
        f.extend(attr("b", &[1, 2, 3, 4]));
        f.extend(attr("a", &[5, 6, 7, 8]));
        f.push(0);
        f.extend(attr("z", &[9, 9, 9, 9]));
        f.extend(attr("c", &[]));
        f.push(0);
        f.push(0);
        f.extend_from_slice(b"tail");
        let mut want = MAGIC.to_vec();
        want.extend_from_slice(&(2 | MULTIPART).to_le_bytes());
        want.extend(attr("a", &[5, 6, 7, 8]));
        want.extend(attr("b", &[1, 2, 3, 4]));
        want.push(0);
        want.extend(attr("c", &[]));
        want.extend(attr("z", &[9, 9, 9, 9]));
        want.push(0);
        want.push(0);
        want.extend_from_slice(b"tail");
        sort_attributes(&mut f).unwrap();
        assert_eq!(f, want);
    }

    #[test]
    fn refuses_what_does_not_parse() {
        assert_eq!(sort_attributes(&mut [0u8; 3]), Err(0));
        let mut f = MAGIC.to_vec();
        f.extend_from_slice(&2u32.to_le_bytes());
        f.extend_from_slice(b"name\0int\0");
        f.extend_from_slice(&100i32.to_le_bytes());
        assert!(sort_attributes(&mut f).is_err());
        let mut f = MAGIC.to_vec();
        f.extend_from_slice(&2u32.to_le_bytes());
        f.extend(attr("a", &[]));
        f.extend(attr("a", &[]));
        f.push(0);
        assert_eq!(sort_attributes(&mut f), Err(8));
    }
}
