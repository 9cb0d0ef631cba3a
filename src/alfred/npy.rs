//! A reader for the NumPy `.npy` files of the floor-plan layouts: little-endian float64
//! arrays in C order (format versions 1, 2 and 3).
//!
//! ```
//! use roblm::alfred::npy::read_f64;
//! let header = "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2), }";
//! let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
//! bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
//! bytes.extend_from_slice(header.as_bytes());
//! bytes.extend_from_slice(&1.5f64.to_le_bytes());
//! bytes.extend_from_slice(&(-0.25f64).to_le_bytes());
//! let a = read_f64(&bytes).unwrap();
//! assert_eq!(a.shape, vec![1, 2]);
//! assert_eq!(a.data, vec![1.5, -0.25]);
//! ```

/// A float64 array: its shape and its values in C (row-major) order.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    /// The dimensions.
    pub shape: Vec<usize>,
    /// The values.
    pub data: Vec<f64>,
}

/// Parses the bytes of a `.npy` file holding a float64 array. The error says what is wrong.
pub fn read_f64(bytes: &[u8]) -> Result<NpyArray, String> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err("not a .npy file (bad magic)".into());
    }
    let major = bytes[6];
    let (header_len, start) = match major {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 => {
            if bytes.len() < 12 {
                return Err("truncated header".into());
            }
            (
                u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
                12,
            )
        }
        v => return Err(format!("unsupported .npy version {v}")),
    };
    let end = start + header_len;
    let header = bytes
        .get(start..end)
        .ok_or("truncated header")
        .and_then(|h| std::str::from_utf8(h).map_err(|_| "header is not text"))?;
    let descr = dict_value(header, "descr").ok_or("header has no 'descr'")?;
    let descr = descr
        .strip_prefix(['\'', '"'])
        .and_then(|d| d.split(['\'', '"']).next())
        .ok_or("malformed 'descr'")?;
    let big_endian = match descr {
        "<f8" | "=f8" | "|f8" => false,
        ">f8" => true,
        other => return Err(format!("dtype {other} is not float64")),
    };
    if dict_value(header, "fortran_order").is_some_and(|v| v.starts_with("True")) {
        return Err("Fortran-order arrays are not supported".into());
    }
    let shape_text = dict_value(header, "shape").ok_or("header has no 'shape'")?;
    let inner = shape_text
        .trim()
        .strip_prefix('(')
        .and_then(|s| s.split(')').next())
        .ok_or("malformed 'shape'")?;
    let shape = inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<usize>()
                .map_err(|_| format!("bad dimension {s:?}"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let count: usize = shape.iter().product();
    let body = &bytes[end.min(bytes.len())..];
    if body.len() < count * 8 {
        return Err(format!(
            "data holds {} bytes, shape {:?} needs {}",
            body.len(),
            shape,
            count * 8
        ));
    }
    let data = body
        .chunks_exact(8)
        .take(count)
        .map(|c| {
            let mut b = [0u8; 8];
            b.copy_from_slice(c);
            if big_endian {
                f64::from_be_bytes(b)
            } else {
                f64::from_le_bytes(b)
            }
        })
        .collect();
    Ok(NpyArray { shape, data })
}

/// The text after `'key':` in a Python dict literal, up to the end of the header.
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let quoted = format!("'{key}'");
    let at = header
        .find(&quoted)
        .or_else(|| header.find(&format!("\"{key}\"")))?;
    let rest = &header[at + quoted.len()..];
    let rest = rest.trim_start().strip_prefix(':')?;
    Some(rest.trim_start())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(header: &str, values: &[f64]) -> Vec<u8> {
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(header.len() as u16).to_le_bytes());
        b.extend_from_slice(header.as_bytes());
        for v in values {
            b.extend_from_slice(&v.to_le_bytes());
        }
        b
    }

    #[test]
    fn reads_two_by_three() {
        let b = file(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }\n",
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        );
        let a = read_f64(&b).unwrap();
        assert_eq!(a.shape, vec![2, 3]);
        assert_eq!(a.data[5], 6.0);
    }

    #[test]
    fn rejects_other_dtypes_and_short_data() {
        let b = file(
            "{'descr': '<i4', 'fortran_order': False, 'shape': (2,), }",
            &[],
        );
        assert!(read_f64(&b).unwrap_err().contains("not float64"));
        let b = file(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }",
            &[1.0],
        );
        assert!(read_f64(&b).unwrap_err().contains("needs 24"));
        assert!(read_f64(b"hello").is_err());
    }
}
