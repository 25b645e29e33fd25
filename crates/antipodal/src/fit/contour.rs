//! The outer contour of a mask by marching squares.
//!
//! The image (values in `[0, 1]`, a binary mask as 0/1) is padded with a ring of zeros, so every
//! iso-line at `level = ½` closes. On each edge of a 2 × 2 cell whose end values straddle the
//! level, the crossing is placed by linear interpolation (the edge's midpoint for a binary
//! mask); each cell joins its crossings pairwise, a saddle cell (diagonal corners above the
//! level) joining them so that the corners below the level stay connected, as scikit-image's
//! `find_contours` does by default. The loops are traced through their shared edges and the
//! one enclosing the largest area is returned: the outer boundary of the largest region.
//! Points are `(x, y) = (column, row) · pixel_size`, pixel centres at integer coordinates.

use nalgebra::Vector2;

use crate::error::{GraspError, Result};

/// The level the contour follows.
pub const LEVEL: f64 = 0.5;

/// The outer contour of a mask.
#[derive(Debug, Clone, PartialEq)]
pub struct MaskContour {
    /// The contour's points, in order, not repeating the first.
    pub points: Vec<Vector2<f64>>,
    /// How many closed loops the mask has (regions and holes).
    pub loops: usize,
}

/// The outer contour of the largest region of `values` (row-major, `rows × cols`).
pub fn contour_from_mask(
    values: &[f64],
    rows: usize,
    cols: usize,
    pixel_size: f64,
) -> Result<MaskContour> {
    if rows == 0 || cols == 0 || rows.checked_mul(cols) != Some(values.len()) {
        return Err(GraspError::BadData(format!(
            "the mask must be a non-empty 2-D image, got {} values for {rows} x {cols}",
            values.len()
        )));
    }
    if !(pixel_size.is_finite() && pixel_size > 0.0) {
        return Err(GraspError::InvalidOption {
            name: "pixel_size",
            reason: format!("must be finite and > 0, got {pixel_size}"),
        });
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(GraspError::BadData(format!(
            "mask pixel ({}, {}) is not finite ({})",
            i / cols,
            i % cols,
            values[i]
        )));
    }
    if !values.iter().any(|&v| v > LEVEL) {
        return Err(GraspError::BadData(
            "the mask is empty: no pixel is above 0.5".into(),
        ));
    }
    // padded image: (rows + 2) x (cols + 2), the image at offset (1, 1)
    let (pr, pc) = (rows + 2, cols + 2);
    let v = |r: usize, c: usize| -> f64 {
        if r == 0 || c == 0 || r > rows || c > cols {
            0.0
        } else {
            values[(r - 1) * cols + (c - 1)]
        }
    };
    // edge ids: horizontal (r, c)-(r, c+1) as r * pc + c; vertical (r, c)-(r+1, c) after them
    let hid = |r: usize, c: usize| r * pc + c;
    let vid = |r: usize, c: usize| pr * pc + r * pc + c;
    let point = |id: usize| -> Vector2<f64> {
        let (vert, k) = if id >= pr * pc {
            (true, id - pr * pc)
        } else {
            (false, id)
        };
        let (r, c) = (k / pc, k % pc);
        let (a, b, dr, dc) = if vert {
            (v(r, c), v(r + 1, c), 1.0, 0.0)
        } else {
            (v(r, c), v(r, c + 1), 0.0, 1.0)
        };
        let s = (LEVEL - a) / (b - a);
        // padded (r, c) is image (r - 1, c - 1)
        Vector2::new(c as f64 - 1.0 + s * dc, r as f64 - 1.0 + s * dr) * pixel_size
    };
    let mut link: Vec<[u32; 2]> = vec![[u32::MAX; 2]; 2 * pr * pc];
    let mut segs: Vec<[usize; 2]> = Vec::new();
    let mut add = |a: usize, b: usize, segs: &mut Vec<[usize; 2]>| {
        let s = segs.len() as u32;
        for e in [a, b] {
            let slot = if link[e][0] == u32::MAX { 0 } else { 1 };
            link[e][slot] = s;
        }
        segs.push([a, b]);
    };
    for r in 0..pr - 1 {
        for c in 0..pc - 1 {
            let (a, b, cc, d) = (v(r, c), v(r, c + 1), v(r + 1, c + 1), v(r + 1, c));
            let case = (a > LEVEL) as u8
                | ((b > LEVEL) as u8) << 1
                | ((cc > LEVEL) as u8) << 2
                | ((d > LEVEL) as u8) << 3;
            let (top, right, bottom, left) = (hid(r, c), vid(r, c + 1), hid(r + 1, c), vid(r, c));
            let centre_high = 0.25 * (a + b + cc + d) > LEVEL;
            match case {
                0 | 15 => {}
                1 | 14 => add(top, left, &mut segs),
                2 | 13 => add(top, right, &mut segs),
                4 | 11 => add(right, bottom, &mut segs),
                8 | 7 => add(bottom, left, &mut segs),
                3 | 12 => add(left, right, &mut segs),
                6 | 9 => add(top, bottom, &mut segs),
                5 => {
                    // TL and BR above the level
                    if centre_high {
                        add(top, right, &mut segs);
                        add(left, bottom, &mut segs);
                    } else {
                        add(top, left, &mut segs);
                        add(right, bottom, &mut segs);
                    }
                }
                _ => {
                    // 10: TR and BL above the level
                    if centre_high {
                        add(top, left, &mut segs);
                        add(right, bottom, &mut segs);
                    } else {
                        add(top, right, &mut segs);
                        add(left, bottom, &mut segs);
                    }
                }
            }
        }
    }
    let mut used = vec![false; segs.len()];
    let mut best: Option<(f64, Vec<Vector2<f64>>)> = None;
    let mut loops = 0;
    for s0 in 0..segs.len() {
        if used[s0] {
            continue;
        }
        loops += 1;
        let mut pts = Vec::new();
        let (start, mut edge) = (segs[s0][0], segs[s0][1]);
        let mut s = s0;
        used[s] = true;
        pts.push(point(start));
        while edge != start {
            pts.push(point(edge));
            let [l0, l1] = link[edge];
            let next = if l0 as usize == s { l1 } else { l0 } as usize;
            s = next;
            used[s] = true;
            let [a, b] = segs[s];
            edge = if a == edge { b } else { a };
        }
        let area = 0.5
            * (0..pts.len())
                .map(|k| {
                    let (p, q) = (pts[k], pts[(k + 1) % pts.len()]);
                    p.x * q.y - p.y * q.x
                })
                .sum::<f64>();
        if best.as_ref().is_none_or(|(a, _)| area.abs() > *a) {
            best = Some((area.abs(), pts));
        }
    }
    let (_, points) = best.expect("a non-empty mask has a contour");
    Ok(MaskContour { points, loops })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(rows: usize, cols: usize, cx: f64, cy: f64, r: f64) -> Vec<f64> {
        let mut m = vec![0.0; rows * cols];
        for i in 0..rows {
            for j in 0..cols {
                if (j as f64 - cx).hypot(i as f64 - cy) <= r {
                    m[i * cols + j] = 1.0;
                }
            }
        }
        m
    }

    #[test]
    fn disc_contour_is_a_circle() {
        let m = disc(60, 80, 40.0, 30.0, 20.0);
        let c = contour_from_mask(&m, 60, 80, 0.5).unwrap();
        assert_eq!(c.loops, 1);
        for p in &c.points {
            let d = (p - Vector2::new(20.0, 15.0)).norm();
            assert!((d - 10.0).abs() < 0.6, "{d}");
        }
        // the crossings of a binary mask sit half-way between pixel centres
        assert!(c
            .points
            .iter()
            .all(|p| ((p.x / 0.5) * 2.0).fract() == 0.0 && ((p.y / 0.5) * 2.0).fract() == 0.0));
    }

    #[test]
    fn largest_region_wins_and_holes_count() {
        let mut m = disc(50, 100, 25.0, 25.0, 15.0);
        let small = disc(50, 100, 80.0, 25.0, 5.0);
        for (a, b) in m.iter_mut().zip(&small) {
            *a = a.max(*b);
        }
        // a hole in the big disc
        for i in 22..28 {
            for j in 22..28 {
                m[i * 100 + j] = 0.0;
            }
        }
        let c = contour_from_mask(&m, 50, 100, 1.0).unwrap();
        assert_eq!(c.loops, 3);
        assert!(c.points.iter().all(|p| p.x < 45.0));
        // the region touching the border is closed by the padding
        let full = vec![1.0; 12];
        let c = contour_from_mask(&full, 3, 4, 1.0).unwrap();
        assert_eq!(c.loops, 1);
        assert!(c.points.iter().any(|p| p.x == -0.5));
    }

    #[test]
    fn bad_masks_are_errors() {
        assert!(contour_from_mask(&[0.0; 6], 2, 3, 1.0)
            .unwrap_err()
            .to_string()
            .contains("empty"));
        assert!(contour_from_mask(&[1.0; 5], 2, 3, 1.0).is_err());
        assert!(contour_from_mask(&[1.0, f64::NAN], 1, 2, 1.0).is_err());
        assert!(contour_from_mask(&[1.0; 4], 2, 2, 0.0).is_err());
    }
}
