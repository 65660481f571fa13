//! NumPy `.npy` format version 1.0 (little-endian, C order), readable by `numpy.load`.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;

fn header(descr: &str, shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape_txt = if shape.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut h = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_txt}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n' padded to a multiple of 64 bytes.
    let total = 10 + h.len() + 1;
    h.push_str(&" ".repeat((64 - total % 64) % 64));
    h.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(h.len() as u16).to_le_bytes());
    out.extend_from_slice(h.as_bytes());
    out
}

/// Writes the header and then the values' little-endian bytes through a buffer (no copy of the
/// data: a large grid costs no second allocation of its size).
fn write<const N: usize>(
    path: &Path,
    head: Vec<u8>,
    values: impl Iterator<Item = [u8; N]>,
) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut w = std::io::BufWriter::new(f);
    w.write_all(&head)
        .and_then(|_| values.into_iter().try_for_each(|b| w.write_all(&b)))
        .and_then(|_| w.flush())
        .map_err(|e| Error::io(path, e))
}

pub fn write_npy_f64(path: &Path, shape: &[usize], data: &[f64]) -> Result<()> {
    assert_eq!(shape.iter().product::<usize>(), data.len());
    write(
        path,
        header("<f8", shape),
        data.iter().map(|v| v.to_le_bytes()),
    )
}

pub fn write_npy_f32(path: &Path, shape: &[usize], data: &[f32]) -> Result<()> {
    assert_eq!(shape.iter().product::<usize>(), data.len());
    write(
        path,
        header("<f4", shape),
        data.iter().map(|v| v.to_le_bytes()),
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn header_is_aligned() {
        for shape in [&[3usize][..], &[512, 512], &[10, 5, 3]] {
            let h = super::header("<f8", shape);
            assert_eq!(h.len() % 64, 0);
            assert_eq!(*h.last().unwrap(), b'\n');
        }
    }
}
