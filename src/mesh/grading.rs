//! Graded node coordinates along one in-plane axis of a plate's FE mesh.
//!
//! Over the fine interval [a, b] the elements are uniform, of size at most `size`, between
//! consecutive required lines (the DE zone's bounds, a support's edges), so every required line
//! is a node line and a DE zone's side is an FE face. Outside it the sizes grow geometrically,
//! `size` g, `size` g^2, ... capped at `max`, scaled by the one factor that makes the last element
//! end on the boundary exactly (the count chosen so that factor is nearest 1). A fine interval
//! that would leave less than one fine element to the boundary is extended to it.

/// How one axis is meshed, m.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisGrading {
    /// Extent of the axis: [0, length].
    pub length: f64,
    /// The fine interval [a, b] (clipped to the axis).
    pub fine: [f64; 2],
    /// Lines that must be nodes (inside the fine interval).
    pub lines: Vec<f64>,
    /// Largest element size over the fine interval.
    pub size: f64,
    /// Ratio of neighbouring sizes outside it, >= 1.
    pub growth: f64,
    /// Largest element size, >= `size`.
    pub max: f64,
}

impl AxisGrading {
    /// Node coordinates, increasing, from exactly 0 to exactly `length`.
    pub fn coordinates(&self) -> Vec<f64> {
        let (len, h) = (self.length, self.size);
        let mut a = self.fine[0].clamp(0.0, len);
        let mut b = self.fine[1].clamp(a, len);
        if a < h {
            a = 0.0;
        }
        if len - b < h {
            b = len;
        }
        let tol = 1e-9 * h;
        let mut required: Vec<f64> = self.lines.iter().copied().filter(|&l| l > a + tol && l < b - tol).collect();
        required.push(a);
        required.push(b);
        required.sort_by(f64::total_cmp);
        required.dedup_by(|x, y| (*x - *y).abs() <= tol);
        let mut out = self.graded(a);
        for w in required.windows(2) {
            let (p, q) = (w[0], w[1]);
            let n = ((q - p) / h - 1e-9).ceil().max(1.0) as usize;
            out.extend((0..n).map(|i| p + (q - p) * i as f64 / n as f64));
        }
        if required.len() == 1 {
            // an empty fine interval: the graded parts meet at a
            out.push(a);
        }
        let mut right = self.graded(len - b);
        right.reverse();
        out.push(b);
        out.extend(right.iter().map(|&d| len - d));
        out.dedup_by(|x, y| (*x - *y).abs() <= tol);
        *out.last_mut().expect("at least the two ends") = len;
        out[0] = 0.0;
        out
    }

    /// The graded nodes over a span of `width` next to the fine interval, as distances from the
    /// boundary, increasing, the boundary (0) included and the fine interval's end excluded.
    fn graded(&self, width: f64) -> Vec<f64> {
        if width <= 0.0 {
            return vec![];
        }
        // sizes outward from the fine interval
        let mut sizes = vec![];
        let mut sum = 0.0;
        let mut s = self.size;
        while sum < width {
            s = (s * self.growth).min(self.max);
            sizes.push(s);
            sum += s;
        }
        // one element fewer if that scales the sizes by a factor nearer 1
        let last = sizes[sizes.len() - 1];
        if sizes.len() > 1 && (sum - last) * sum > width * width {
            sizes.pop();
            sum -= last;
        }
        let scale = width / sum;
        // distances from the boundary: the outermost element first
        let mut out = Vec::with_capacity(sizes.len());
        let mut d = 0.0;
        for s in sizes.iter().rev() {
            out.push(d);
            d += s * scale;
        }
        out
    }
}
