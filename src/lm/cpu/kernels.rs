//! The arithmetic of a CPU decoding step over plain `f32` slices: matrix products with a
//! bias, layer norm, the activations, an exponential that vectorises, softmax and
//! log-softmax.
//!
//! Each kernel is written once as an `#[inline(always)]` body and compiled three times:
//! for the baseline target and, on x86-64, with AVX2 and FMA and with AVX-512 enabled,
//! the best one the CPU has chosen at run time (the body then becomes fused multiply-adds
//! over 8 or 16 lanes). Every sum keeps its order in every tier, so the two vector tiers
//! give the same bits; the portable one agrees with them to rounding (it does not fuse).

use crate::lm::config::Activation;

/// The portable bodies: plain multiply-adds, whatever the CPU.
pub(crate) const PORTABLE: u8 = 0;
/// AVX2 and FMA: fused multiply-adds over 8 lanes.
pub(crate) const AVX2: u8 = 1;
/// AVX-512 (with AVX2 and FMA): fused multiply-adds over 16 lanes, and twice the rows per
/// block of a product (32 vector registers hold their accumulators).
pub(crate) const AVX512: u8 = 2;

/// `a * b + c`, fused where the body is compiled with FMA.
#[inline(always)]
fn madd<const LEVEL: u8>(a: f32, b: f32, c: f32) -> f32 {
    if LEVEL >= AVX2 {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// The best tier of bodies this CPU runs, at most the one `ROBLM_CPU_KERNELS` names
/// (`portable`, `avx2` or `avx512`: for comparing tiers on one machine), read once.
#[inline]
pub(crate) fn level() -> u8 {
    static LEVEL: std::sync::OnceLock<u8> = std::sync::OnceLock::new();
    *LEVEL.get_or_init(|| {
        let cap = match std::env::var("ROBLM_CPU_KERNELS").as_deref() {
            Ok("portable") => PORTABLE,
            Ok("avx2") => AVX2,
            _ => AVX512,
        };
        detected().min(cap)
    })
}

/// The best tier the CPU has.
fn detected() -> u8 {
    #[cfg(target_arch = "x86_64")]
    {
        let avx2 = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
        if avx2 && std::is_x86_feature_detected!("avx512f") {
            AVX512
        } else if avx2 {
            AVX2
        } else {
            PORTABLE
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        PORTABLE
    }
}

/// Defines the public kernel `$name` over `$body`, with twins of the body compiled for
/// AVX2 + FMA (`$avx`) and for AVX-512 (`$avx512`) that `$name` runs when the CPU has
/// them (else the portable `$body::<PORTABLE>`).
macro_rules! kernel {
    ($(#[$meta:meta])* pub fn $name:ident, $avx:ident, $avx512:ident => $body:ident ( $($arg:ident : $ty:ty),* $(,)? )) => {
        $(#[$meta])*
        #[allow(clippy::too_many_arguments)]
        pub fn $name($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                match level() {
                    // SAFETY: the twins only differ from the portable body in the
                    // instructions they may use, and the CPU was found to have them.
                    AVX512 => return unsafe { $avx512($($arg),*) },
                    AVX2 => return unsafe { $avx($($arg),*) },
                    _ => {}
                }
            }
            $body::<PORTABLE>($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        #[allow(clippy::too_many_arguments)]
        fn $avx($($arg: $ty),*) {
            $body::<AVX2>($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx2,fma")]
        #[allow(clippy::too_many_arguments)]
        fn $avx512($($arg: $ty),*) {
            $body::<AVX512>($($arg),*)
        }
    };
}

/// Columns of the output computed together (two AVX2 registers, one AVX-512 register).
const COLS: usize = 16;

/// A `k × n` matrix laid out for [`matmul`]: strips of `COLS` columns one after another,
/// each strip `k` rows of `COLS` values (the last strip padded with zeros), so that the
/// product reads each strip once, front to back.
#[derive(Debug, Clone, Default)]
pub struct Packed {
    data: Vec<f32>,
    k: usize,
    n: usize,
}

impl Packed {
    /// Packs a row-major `k × n` matrix.
    pub fn new(w: &[f32], k: usize, n: usize) -> Self {
        Self::from_fn(k, n, |row, col| w[row * n + col])
    }

    /// Packs the `k × n` matrix whose value at `(row, col)` is `at(row, col)`.
    pub fn from_fn(k: usize, n: usize, at: impl Fn(usize, usize) -> f32) -> Self {
        let strips = n.div_ceil(COLS);
        let mut data = vec![0.0f32; strips * k * COLS];
        for strip in 0..strips {
            for row in 0..k {
                for j in 0..COLS {
                    let col = strip * COLS + j;
                    if col < n {
                        data[(strip * k + row) * COLS + j] = at(row, col);
                    }
                }
            }
        }
        Packed { data, k, n }
    }

    /// Columns.
    pub fn cols(&self) -> usize {
        self.n
    }
}

kernel! {
    /// `out[m × n] = x[m × k] · w + bias` (row-major `x` and `out`; no bias: zero), or
    /// `out += x · w + bias` with `accumulate`. `x` must hold `m × k` values and `out`
    /// `m × n`.
    pub fn matmul, matmul_avx2, matmul_avx512 => matmul_body(
        x: &[f32],
        m: usize,
        w: &Packed,
        bias: Option<&[f32]>,
        out: &mut [f32],
        accumulate: bool,
    )
}

#[inline(always)]
fn matmul_body<const LEVEL: u8>(
    x: &[f32],
    m: usize,
    w: &Packed,
    bias: Option<&[f32]>,
    out: &mut [f32],
    accumulate: bool,
) {
    let (k, n) = (w.k, w.n);
    let (x, out) = (&x[..m * k], &mut out[..m * n]);
    // Column strips outside, rows inside: a strip stays in the first-level cache for
    // every block of rows. Blocks of 8 rows where AVX-512's 32 registers hold their
    // accumulators, of 4 (two AVX2 registers a row, half of AVX2's 16) otherwise and for
    // the rows left over, then one by one.
    for (strip, panel) in w.data.chunks_exact(k * COLS).enumerate() {
        let c0 = strip * COLS;
        let cols = COLS.min(n - c0);
        let mut r0 = 0;
        while LEVEL >= AVX512 && r0 + 8 <= m {
            let acc = block::<LEVEL, 8>(x, r0, k, panel);
            store(&acc, (r0, c0, cols, n), bias, out, accumulate);
            r0 += 8;
        }
        while r0 + 4 <= m {
            let acc = block::<LEVEL, 4>(x, r0, k, panel);
            store(&acc, (r0, c0, cols, n), bias, out, accumulate);
            r0 += 4;
        }
        for r in r0..m {
            let acc = block::<LEVEL, 1>(x, r, k, panel);
            store(&acc, (r, c0, cols, n), bias, out, accumulate);
        }
    }
}

/// `R` rows (from `r0`) of `x` times one packed strip.
#[inline(always)]
fn block<const LEVEL: u8, const R: usize>(
    x: &[f32],
    r0: usize,
    k: usize,
    panel: &[f32],
) -> [[f32; COLS]; R] {
    let mut acc = [[0.0f32; COLS]; R];
    let rows: [&[f32]; R] = std::array::from_fn(|r| &x[(r0 + r) * k..(r0 + r + 1) * k]);
    for (kk, wrow) in panel.chunks_exact(COLS).enumerate() {
        for (acc_row, xr) in acc.iter_mut().zip(&rows) {
            let a = xr[kk];
            for (slot, &b) in acc_row.iter_mut().zip(wrow) {
                *slot = madd::<LEVEL>(a, b, *slot);
            }
        }
    }
    acc
}

/// Writes (or adds) accumulated rows to `out` at `(r0, c0)`, `cols` of them real.
#[inline(always)]
fn store<const R: usize>(
    acc: &[[f32; COLS]; R],
    (r0, c0, cols, n): (usize, usize, usize, usize),
    bias: Option<&[f32]>,
    out: &mut [f32],
    accumulate: bool,
) {
    for (r, acc_row) in acc.iter().enumerate() {
        let o = &mut out[(r0 + r) * n + c0..(r0 + r) * n + c0 + cols];
        match bias {
            Some(b) => {
                for ((o, &s), &b) in o.iter_mut().zip(acc_row).zip(&b[c0..c0 + cols]) {
                    *o = if accumulate { *o + s + b } else { s + b };
                }
            }
            None => {
                for (o, &s) in o.iter_mut().zip(acc_row) {
                    *o = if accumulate { *o + s } else { s };
                }
            }
        }
    }
}

kernel! {
    /// Layer norm of each `width`-wide row of `x` into `out` (`eps` added to the variance).
    pub fn layer_norm, layer_norm_avx2, layer_norm_avx512 => layer_norm_body(
        x: &[f32],
        width: usize,
        gamma: &[f32],
        beta: &[f32],
        eps: f32,
        out: &mut [f32],
    )
}

#[inline(always)]
fn layer_norm_body<const LEVEL: u8>(
    x: &[f32],
    width: usize,
    gamma: &[f32],
    beta: &[f32],
    eps: f32,
    out: &mut [f32],
) {
    if width == 0 {
        return;
    }
    let (gamma, beta) = (&gamma[..width], &beta[..width]);
    for (row, o) in x.chunks_exact(width).zip(out.chunks_exact_mut(width)) {
        let mean = sum(row) / width as f32;
        let mut acc = [0.0f32; 8];
        let chunks = row.chunks_exact(8);
        let mut var: f32 = chunks
            .remainder()
            .iter()
            .map(|v| (v - mean) * (v - mean))
            .sum();
        for chunk in chunks {
            for (a, &v) in acc.iter_mut().zip(chunk) {
                *a += (v - mean) * (v - mean);
            }
        }
        var = (var + acc.iter().sum::<f32>()) / width as f32;
        let inv = 1.0 / (var + eps).sqrt();
        for (((o, &v), &g), &b) in o.iter_mut().zip(row).zip(gamma).zip(beta) {
            *o = madd::<LEVEL>((v - mean) * inv, g, b);
        }
    }
}

/// `e^x` to about two units in the last place, branch-free so that loops over it
/// vectorise; `x` below -87 gives 0, above 88 the largest finite power.
#[inline(always)]
fn exp<const LEVEL: u8>(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    // ln 2 split in two so that n * ln 2 is exact for the n that occur.
    const LN2_HI: f32 = 0.693_145_75;
    const LN2_LO: f32 = 1.428_606_8e-6;
    let x = x.clamp(-87.0, 88.0);
    let n = (x * LOG2E + 0.5).floor();
    let r = madd::<LEVEL>(-n, LN2_LO, madd::<LEVEL>(-n, LN2_HI, x));
    // e^r on [-ln2/2, ln2/2]: Taylor to degree 6.
    let mut p = 1.0 / 720.0;
    p = madd::<LEVEL>(p, r, 1.0 / 120.0);
    p = madd::<LEVEL>(p, r, 1.0 / 24.0);
    p = madd::<LEVEL>(p, r, 1.0 / 6.0);
    p = madd::<LEVEL>(p, r, 0.5);
    p = madd::<LEVEL>(p, r, 1.0);
    p = madd::<LEVEL>(p, r, 1.0);
    let scale = f32::from_bits(((n as i32 + 127) as u32) << 23);
    p * scale
}

/// Replaces every value `v` by `e^(v - max)` and returns their sum (eight partial sums,
/// so that the loop vectorises).
#[inline(always)]
fn exp_shifted<const LEVEL: u8>(values: &mut [f32], max: f32) -> f32 {
    let mut acc = [0.0f32; 8];
    let mut chunks = values.chunks_exact_mut(8);
    for chunk in &mut chunks {
        for (v, a) in chunk.iter_mut().zip(acc.iter_mut()) {
            *v = exp::<LEVEL>(*v - max);
            *a += *v;
        }
    }
    let mut sum: f32 = acc.iter().sum();
    for v in chunks.into_remainder() {
        *v = exp::<LEVEL>(*v - max);
        sum += *v;
    }
    sum
}

/// The sum of `values` in eight partial sums (so that the loop vectorises).
#[inline(always)]
fn sum(values: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let chunks = values.chunks_exact(8);
    let rest: f32 = chunks.remainder().iter().sum();
    for chunk in chunks {
        for (a, &v) in acc.iter_mut().zip(chunk) {
            *a += v;
        }
    }
    acc.iter().sum::<f32>() + rest
}

/// The largest of `values` (eight partial maxima).
#[inline(always)]
fn max(values: &[f32]) -> f32 {
    let mut acc = [f32::NEG_INFINITY; 8];
    let chunks = values.chunks_exact(8);
    let rest = chunks
        .remainder()
        .iter()
        .copied()
        .fold(f32::NEG_INFINITY, f32::max);
    for chunk in chunks {
        for (a, &v) in acc.iter_mut().zip(chunk) {
            *a = a.max(v);
        }
    }
    acc.iter().copied().fold(rest, f32::max)
}

kernel! {
    /// Applies `act` to every value in place.
    pub fn activate, activate_avx2, activate_avx512 => activate_body(values: &mut [f32], act: Activation)
}

#[inline(always)]
fn activate_body<const LEVEL: u8>(values: &mut [f32], act: Activation) {
    match act {
        Activation::GeluTanh => {
            const C: f32 = 0.797_884_6; // sqrt(2 / pi)
            for v in values.iter_mut() {
                let x = *v;
                let u = C * madd::<LEVEL>(0.044715 * x, x * x, x);
                // tanh(u) = 1 - 2 / (e^{2u} + 1)
                let t = 1.0 - 2.0 / (exp::<LEVEL>(2.0 * u) + 1.0);
                *v = 0.5 * x * (1.0 + t);
            }
        }
        Activation::Gelu => {
            for v in values.iter_mut() {
                let x = *v;
                *v = 0.5 * x * (1.0 + erf::<LEVEL>(x * std::f32::consts::FRAC_1_SQRT_2));
            }
        }
        Activation::Relu => {
            for v in values.iter_mut() {
                *v = v.max(0.0);
            }
        }
    }
}

/// The error function (Abramowitz and Stegun 7.1.26 with the exponential above; absolute
/// error under 1.5e-7).
#[inline(always)]
fn erf<const LEVEL: u8>(x: f32) -> f32 {
    let a = x.abs();
    let t = 1.0 / madd::<LEVEL>(0.327_591_1, a, 1.0);
    let mut p = 1.061_405_4;
    p = madd::<LEVEL>(p, t, -1.453_152_1);
    p = madd::<LEVEL>(p, t, 1.421_413_8);
    p = madd::<LEVEL>(p, t, -0.284_496_74);
    p = madd::<LEVEL>(p, t, 0.254_829_6);
    let y = 1.0 - p * t * exp::<LEVEL>(-a * a);
    y.copysign(x)
}

kernel! {
    /// Log-softmax of `values` in place.
    pub fn log_softmax, log_softmax_avx2, log_softmax_avx512 => log_softmax_body(values: &mut [f32])
}

#[inline(always)]
fn log_softmax_body<const LEVEL: u8>(values: &mut [f32]) {
    let top = max(values);
    let mut total = 0.0f32;
    let mut acc = [0.0f32; 8];
    let chunks = values.chunks_exact(8);
    for v in chunks.remainder() {
        total += exp::<LEVEL>(v - top);
    }
    for chunk in chunks {
        for (a, &v) in acc.iter_mut().zip(chunk) {
            *a += exp::<LEVEL>(v - top);
        }
    }
    total += acc.iter().sum::<f32>();
    let shift = top + total.ln();
    for v in values.iter_mut() {
        *v -= shift;
    }
}

kernel! {
    /// Attention of one head of one query: over a shared prompt whose scores are already
    /// in `trunk` (unscaled `q · k`; empty without one) and over the row's own positions
    /// `nodes` (`q · k` taken here), in causal order: scales and
    /// softmaxes the scores of both together, leaves the prompt's weights in `trunk` (their
    /// values are applied by the caller as one product for all rows) and writes the own
    /// positions' weighted values to `out`. `keys` and `values` hold one `width`-wide row per
    /// position, the head's part at `offset`; `scores` is scratch space.
    pub fn attend, attend_avx2, attend_avx512 => attend_body(
        q: &[f32],
        trunk: &mut [f32],
        keys: &[f32],
        values: &[f32],
        nodes: &[u32],
        layout: (usize, usize),
        scale: f32,
        scores: &mut Vec<f32>,
        out: &mut [f32],
    )
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn attend_body<const LEVEL: u8>(
    q: &[f32],
    trunk: &mut [f32],
    keys: &[f32],
    values: &[f32],
    nodes: &[u32],
    (width, offset): (usize, usize),
    scale: f32,
    scores: &mut Vec<f32>,
    out: &mut [f32],
) {
    let d = q.len();
    scores.clear();
    for &node in nodes {
        let at = node as usize * width + offset;
        scores.push(dot(q, &keys[at..at + d]) * scale);
    }
    for s in trunk.iter_mut() {
        *s *= scale;
    }
    let top = max(trunk).max(max(scores));
    let inv = 1.0 / (exp_shifted::<LEVEL>(trunk, top) + exp_shifted::<LEVEL>(scores, top));
    for s in trunk.iter_mut() {
        *s *= inv;
    }
    out.fill(0.0);
    for (&p, &node) in scores.iter().zip(nodes) {
        let at = node as usize * width + offset;
        axpy(p * inv, &values[at..at + d], out);
    }
}

/// The dot product of two equally long slices.
#[inline(always)]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    // Eight partial sums so that the loop vectorises without reassociating.
    let mut acc = [0.0f32; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for i in 0..8 {
            acc[i] += x[i] * y[i];
        }
    }
    let mut s: f32 = acc.iter().sum();
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// `out += a * x`.
#[inline(always)]
pub fn axpy(a: f32, x: &[f32], out: &mut [f32]) {
    for (o, &v) in out.iter_mut().zip(x) {
        *o += a * v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(x: &[f32], (m, k, n): (usize, usize, usize), w: &[f32], b: &[f32]) -> Vec<f32> {
        let mut out = vec![0.0; m * n];
        for r in 0..m {
            for c in 0..n {
                let mut s = b[c] as f64;
                for kk in 0..k {
                    s += x[r * k + kk] as f64 * w[kk * n + c] as f64;
                }
                out[r * n + c] = s as f32;
            }
        }
        out
    }

    fn values(len: usize, seed: u32) -> Vec<f32> {
        (0..len)
            .map(|i| (((i as u32).wrapping_mul(2_654_435_761) ^ seed) % 1000) as f32 / 500.0 - 1.0)
            .collect()
    }

    #[test]
    fn matmul_matches_the_naive_product_on_every_shape_edge() {
        for &(m, k, n) in &[
            (1, 1, 1),
            (3, 5, 17),
            (4, 16, 16),
            (9, 33, 47),
            (8, 128, 384),
        ] {
            let (x, w, b) = (values(m * k, 1), values(k * n, 2), values(n, 3));
            let want = naive(&x, (m, k, n), &w, &b);
            let packed = Packed::new(&w, k, n);
            let mut got = vec![0.0; m * n];
            matmul(&x, m, &packed, Some(&b), &mut got, false);
            for (g, e) in got.iter().zip(&want) {
                assert!(
                    (g - e).abs() < 1e-4 * (1.0 + e.abs()),
                    "{m}x{k}x{n}: {g} vs {e}"
                );
            }
            // Accumulating adds the product to what is there.
            let mut acc = vec![1.0; m * n];
            matmul(&x, m, &packed, Some(&b), &mut acc, true);
            for (a, e) in acc.iter().zip(&want) {
                assert!((a - 1.0 - e).abs() < 1e-4 * (1.0 + e.abs()));
            }
            // The portable body gives the same numbers to rounding.
            let mut portable = vec![0.0; m * n];
            matmul_body::<PORTABLE>(&x, m, &packed, Some(&b), &mut portable, false);
            for (p, g) in portable.iter().zip(&got) {
                assert!((p - g).abs() < 1e-4 * (1.0 + g.abs()));
            }
        }
    }

    /// Every kernel of the vector tiers this CPU has, on the same inputs: the same bits
    /// (each sum keeps its order in every tier).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_vector_tiers_give_the_same_bits() {
        let tiers = detected();
        if tiers < AVX512 {
            eprintln!("skipped: this CPU has no AVX-512, one vector tier only");
            return;
        }
        for &(m, k, n) in &[(1, 7, 5), (8, 128, 384), (13, 128, 2126), (3, 512, 128)] {
            let (x, w, b) = (values(m * k, 4), values(k * n, 5), values(n, 6));
            let packed = Packed::new(&w, k, n);
            let (mut a, mut z) = (vec![0.5; m * n], vec![0.5; m * n]);
            // SAFETY: the CPU has both tiers (checked above).
            unsafe {
                matmul_avx2(&x, m, &packed, Some(&b), &mut a, true);
                matmul_avx512(&x, m, &packed, Some(&b), &mut z, true);
            }
            assert_eq!(bits(&a), bits(&z), "matmul {m}x{k}x{n}");
        }
        let x = values(8 * 128, 7);
        let (gamma, beta) = (values(128, 8), values(128, 9));
        let (mut a, mut z) = (vec![0.0; 8 * 128], vec![0.0; 8 * 128]);
        // SAFETY: as above.
        unsafe {
            layer_norm_avx2(&x, 128, &gamma, &beta, 1e-5, &mut a);
            layer_norm_avx512(&x, 128, &gamma, &beta, 1e-5, &mut z);
        }
        assert_eq!(bits(&a), bits(&z), "layer norm");
        for act in [Activation::GeluTanh, Activation::Gelu, Activation::Relu] {
            let (mut a, mut z) = (x.clone(), x.clone());
            // SAFETY: as above.
            unsafe {
                activate_avx2(&mut a, act);
                activate_avx512(&mut z, act);
            }
            assert_eq!(bits(&a), bits(&z), "{act:?}");
        }
        let (mut a, mut z) = (values(2126, 10), values(2126, 10));
        // SAFETY: as above.
        unsafe {
            log_softmax_avx2(&mut a);
            log_softmax_avx512(&mut z);
        }
        assert_eq!(bits(&a), bits(&z), "log-softmax");
        let (q, keys, vals) = (values(32, 11), values(20 * 128, 12), values(20 * 128, 13));
        let nodes: Vec<u32> = vec![2, 5, 6, 11, 19];
        let (mut ta, mut tz) = (values(9, 14), values(9, 14));
        let (mut oa, mut oz) = (vec![0.0; 32], vec![0.0; 32]);
        let (mut sa, mut sz) = (Vec::new(), Vec::new());
        // SAFETY: as above.
        unsafe {
            attend_avx2(
                &q,
                &mut ta,
                &keys,
                &vals,
                &nodes,
                (128, 64),
                0.17,
                &mut sa,
                &mut oa,
            );
            attend_avx512(
                &q,
                &mut tz,
                &keys,
                &vals,
                &nodes,
                (128, 64),
                0.17,
                &mut sz,
                &mut oz,
            );
        }
        assert_eq!((bits(&ta), bits(&oa)), (bits(&tz), bits(&oz)), "attention");
    }

    #[cfg(target_arch = "x86_64")]
    fn bits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|f| f.to_bits()).collect()
    }

    #[test]
    fn exponential_and_activations_are_accurate() {
        for i in -2000..=2000 {
            let x = i as f32 / 40.0;
            let want = (x as f64).exp();
            let got = exp::<PORTABLE>(x) as f64;
            assert!(
                ((got - want) / want).abs() < 5e-7,
                "exp({x}) = {got}, want {want}"
            );
            let fused = exp::<AVX2>(x) as f64;
            assert!(((fused - want) / want).abs() < 5e-7);
            let erf_want = libm_erf(x as f64);
            let e = erf::<PORTABLE>(x) as f64;
            assert!(
                (e - erf_want).abs() < 3e-7,
                "erf({x}) = {e}, want {erf_want}"
            );
        }
        assert_eq!(exp::<PORTABLE>(-1000.0), exp::<PORTABLE>(-87.0));
        assert!(exp::<PORTABLE>(1000.0).is_finite());
        let mut v: Vec<f32> = (-50..50).map(|i| i as f32 / 10.0).collect();
        let xs = v.clone();
        activate(&mut v, Activation::GeluTanh);
        for (&x, &g) in xs.iter().zip(&v) {
            let x = x as f64;
            let want = 0.5
                * x
                * (1.0 + ((2.0 / std::f64::consts::PI).sqrt() * (x + 0.044715 * x * x * x)).tanh());
            assert!((g as f64 - want).abs() < 1e-6, "gelu({x})");
        }
    }

    /// erf through its series / continued fraction in f64 (reference only).
    fn libm_erf(x: f64) -> f64 {
        // erf(x) = 2/sqrt(pi) * sum_{n} (-1)^n x^{2n+1} / (n! (2n+1)), fine for |x| <= 4;
        // beyond 4, erf is 1 to within 2e-8.
        if x.abs() > 4.0 {
            return x.signum();
        }
        let mut sum = 0.0;
        let mut term = x;
        let mut n = 0.0;
        while term.abs() > 1e-17 || n < 5.0 {
            sum += term / (2.0 * n + 1.0);
            n += 1.0;
            term *= -x * x / n;
            if n > 200.0 {
                break;
            }
        }
        sum * 2.0 / std::f64::consts::PI.sqrt()
    }

    #[test]
    fn softmaxes_normalise() {
        let mut v = vec![1.0f32, 2.0, 3.0, -40.0];
        let mut l = v.clone();
        let top = max(&v);
        let total = exp_shifted::<PORTABLE>(&mut v, top);
        v.iter_mut().for_each(|p| *p /= total);
        assert!((v.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        log_softmax(&mut l);
        for (p, lp) in v.iter().zip(&l) {
            assert!((p.ln() - lp).abs() < 1e-5);
        }
    }
}
