//! The seeded sample generators behind every Monte Carlo estimate: independent uniform
//! numbers, stratified (jittered) numbers, and Owen-scrambled Sobol points.
//!
//! A render picks a [`SamplerKind`]; [`PixelSamples`] fixes it with the render's samples per
//! pixel, and [`PixelSamples::sampler`] gives the [`Sampler`] of one (seed, pixel, sample).
//! Integrators see only [`Sampler::next_1d`] and [`Sampler::next_2d`]; which generator answers
//! is an enum match inside them, with no allocation and no dynamic dispatch.
//!
//! ## Dimensions
//! Every call to `next_1d` or `next_2d` opens a new *dimension* (numbered from 0 within a
//! sample: the pixel filter takes dimension 0, the lens 1, then the integrator's calls in
//! order). The stratified and Sobol generators give each dimension its own randomisation,
//! derived by hashing (seed, pixel, dimension), so that every bounce's dimensions are as well
//! distributed as the first ones ("padding", pbrt-v4's `PaddedSobolSampler`).
//!
//! ## Sobol
//! A 2D dimension of sample `i` is the point
//! `(owen_sx(v0(j)), owen_sy(v1(j)))` with `j = owen_s(i)`: `v0` and `v1` are the first two
//! dimensions of the Sobol sequence (van der Corput and its Pascal-matrix companion, a
//! (0,2)-sequence in base 2), `owen_s` is a hash-based nested uniform (Owen) scramble with a
//! seed `s` hashed from (seed, pixel, dimension). Scrambling the index (Burley 2020,
//! "Practical hash-based Owen scrambling") maps every aligned block of `2^m` indices onto an
//! aligned block of `2^m` Sobol indices, so each prefix of `2^m` samples of a pixel is still a
//! (0,m,2)-net, while different dimensions get differently ordered points and do not
//! correlate. Scrambling the values makes each point uniformly distributed over the seeds,
//! which is what keeps the estimates unbiased. A 1D dimension is the van der Corput
//! coordinate alone. Sample counts that are not powers of two are a prefix of a net: still
//! unbiased, stratified up to the largest power of two below the count.

use glam::Vec2;
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg32;
use std::fmt;
use std::str::FromStr;

/// Which sample generator a render uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SamplerKind {
    /// Independent uniform numbers from a PCG32 stream per (seed, pixel, sample).
    Independent,
    /// Jittered strata: dimension `d` of sample `i` of `n` lies in stratum
    /// `pi_d(i)` of `n` (1D) or of an `a x b` grid with `a b = n` (2D), `pi_d` a hashed
    /// permutation of `0..n`, jittered uniformly within it.
    Stratified,
    /// Owen-scrambled, index-shuffled Sobol (0,2)-sequence points per dimension: the
    /// default, since at equal time it beats the others on `cornell` (docs/sampling.md).
    #[default]
    Sobol,
}

impl SamplerKind {
    /// Every kind, in command-line order.
    pub const ALL: [SamplerKind; 3] = [
        SamplerKind::Independent,
        SamplerKind::Stratified,
        SamplerKind::Sobol,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Independent => "independent",
            SamplerKind::Stratified => "stratified",
            SamplerKind::Sobol => "sobol",
        }
    }
}

impl fmt::Display for SamplerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A sampler name that is not one of [`SamplerKind::ALL`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown sampler '{0}' (expected independent, stratified or sobol)")]
pub struct UnknownSampler(pub String);

impl FromStr for SamplerKind {
    type Err = UnknownSampler;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        SamplerKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownSampler(s.to_string()))
    }
}

/// A sampler kind fixed for one render: the kind and the samples per pixel it stratifies
/// over (only the stratified kind uses the count; the others are progressive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelSamples {
    kind: SamplerKind,
    count: u32,
    /// Columns `a` of the 2D stratified grid: the largest divisor of `count` at most
    /// `sqrt(count)`, so that `a x (count / a)` cells are as square as `count` allows.
    columns: u32,
}

impl PixelSamples {
    /// `kind` for renders of at most `spp` samples per pixel (0 is taken as 1).
    pub fn new(kind: SamplerKind, spp: u32) -> Self {
        let count = spp.max(1);
        let columns = match kind {
            SamplerKind::Stratified => {
                let root = count.isqrt();
                (1..=root)
                    .rev()
                    .find(|a| count.is_multiple_of(*a))
                    .unwrap_or(1)
            }
            SamplerKind::Independent | SamplerKind::Sobol => 1,
        };
        PixelSamples {
            kind,
            count,
            columns,
        }
    }

    /// The kind.
    pub fn kind(&self) -> SamplerKind {
        self.kind
    }

    /// The sampler of sample `sample` of pixel `pixel` (a linear index) under `seed`.
    #[inline]
    pub fn sampler(&self, seed: u64, pixel: u64, sample: u64) -> Sampler {
        let key = stream_key(seed, pixel);
        let generator = match self.kind {
            SamplerKind::Independent => Generator::Independent,
            SamplerKind::Stratified => Generator::Stratified {
                count: self.count,
                columns: self.columns,
            },
            SamplerKind::Sobol => Generator::Sobol,
        };
        // Sobol points draw no independent numbers: seeding PCG32 (a tenth of a path's
        // sampling cost in callgrind) is left to the kinds that use it.
        let rng = match self.kind {
            SamplerKind::Sobol => Pcg32::new(0, 0),
            SamplerKind::Independent | SamplerKind::Stratified => {
                Pcg32::seed_from_u64(mix64(key ^ sample.wrapping_mul(SAMPLE_MIX)))
            }
        };
        Sampler {
            rng,
            generator,
            key,
            sample: sample as u32,
            reversed_sample: reverse(sample as u32),
            dimension: 0,
        }
    }
}

/// Uniform numbers in `[0, 1)` for one (pixel, sample) pair.
///
/// Created by [`PixelSamples::sampler`] (or [`Sampler::new`] for an independent stream). The
/// numbers depend only on (kind, seed, pixel, sample), never on which thread renders the
/// sample or in which order tiles are processed: images are bit-identical for any thread
/// count.
pub struct Sampler {
    /// Independent numbers, and the stratified kind's jitter.
    rng: Pcg32,
    generator: Generator,
    /// Hash of (seed, pixel), from which each dimension's randomisation is derived.
    key: u64,
    sample: u32,
    /// `sample` with its bits reversed: what the Sobol index scramble hashes (computed
    /// once per sample rather than once per dimension).
    reversed_sample: u32,
    /// Dimensions drawn so far.
    dimension: u32,
}

/// The generator behind a [`Sampler`].
#[derive(Clone, Copy)]
enum Generator {
    Independent,
    Stratified { count: u32, columns: u32 },
    Sobol,
}

/// SplitMix64's finaliser: a bijective 64-bit mixer.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The hash of (seed, pixel) that every stream of a pixel starts from.
fn stream_key(seed: u64, pixel: u64) -> u64 {
    let a = mix64(seed ^ 0x9e37_79b9_7f4a_7c15);
    mix64(a ^ pixel.wrapping_mul(0xd1b5_4a32_d192_ed03))
}

/// 24 high bits of `v` as a number in `[0, 1)` (every value exactly representable).
#[inline]
fn unit(v: u32) -> f32 {
    (v >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// The `i`-th point of the first Sobol dimension (van der Corput in base 2), as 32 bits of a
/// binary fraction: the bits of `i` mirrored about the binary point.
#[inline]
pub fn sobol_0(i: u32) -> u32 {
    i.reverse_bits()
}

/// The `i`-th point of the second Sobol dimension, as 32 bits of a binary fraction: the XOR
/// of the direction numbers `v_k` of the set bits `k` of `i`, with `v_0 = 2^31` and
/// `v_{k+1} = v_k ^ (v_k >> 1)` (the rows of Pascal's triangle mod 2).
#[inline]
pub fn sobol_1(i: u32) -> u32 {
    sobol_1_reversed(i).reverse_bits()
}

/// [`sobol_1`] with its bits reversed, the form the Owen scramble hashes. The map is linear
/// over GF(2), and so is bit reversal: it is evaluated a byte of `i` at a time from tables
/// of the XORs of the reversed direction numbers.
#[inline]
fn sobol_1_reversed(i: u32) -> u32 {
    let t = &SOBOL_1_REVERSED_BYTES;
    t[0][(i & 0xff) as usize]
        ^ t[1][((i >> 8) & 0xff) as usize]
        ^ t[2][((i >> 16) & 0xff) as usize]
        ^ t[3][(i >> 24) as usize]
}

/// `SOBOL_1_REVERSED_BYTES[k][b]`: the XOR of the reversed direction numbers
/// `reverse(v_{8k + j})` of the set bits `j` of the byte `b`.
static SOBOL_1_REVERSED_BYTES: [[u32; 256]; 4] = byte_tables(sobol_1_reversed_columns());

/// The reversed direction numbers `reverse(v_k)` of [`sobol_1`]: the columns of the linear
/// map [`sobol_1_reversed`].
const fn sobol_1_reversed_columns() -> [u32; 32] {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    let mut k = 1;
    while k < 32 {
        v[k] = v[k - 1] ^ (v[k - 1] >> 1);
        k += 1;
    }
    let mut k = 0;
    while k < 32 {
        v[k] = v[k].reverse_bits();
        k += 1;
    }
    v
}

/// The tables that evaluate a linear map over GF(2) a byte at a time: `t[k][b]` is the
/// XOR of the images `columns[8k + j]` of the set bits `j` of the byte `b`.
const fn byte_tables(columns: [u32; 32]) -> [[u32; 256]; 4] {
    let mut t = [[0u32; 256]; 4];
    let mut byte = 0;
    while byte < 4 {
        let mut b = 0;
        while b < 256 {
            let mut x = 0;
            let mut j = 0;
            while j < 8 {
                if b & (1 << j) != 0 {
                    x ^= columns[8 * byte + j];
                }
                j += 1;
            }
            t[byte][b] = x;
            b += 1;
        }
        byte += 1;
    }
    t
}

/// `v.reverse_bits()`. x86-64 has no bit-reversal instruction: `reverse_bits` is some 23
/// instructions there, a third of a Sobol dimension's cost in callgrind, and four lookups in
/// [`REVERSED_BYTES`] are 14. Elsewhere (aarch64's `rbit`) the instruction is used.
#[inline]
fn reverse(v: u32) -> u32 {
    if cfg!(target_arch = "x86_64") {
        let t = &REVERSED_BYTES;
        t[0][(v & 0xff) as usize]
            | t[1][((v >> 8) & 0xff) as usize]
            | t[2][((v >> 16) & 0xff) as usize]
            | t[3][(v >> 24) as usize]
    } else {
        v.reverse_bits()
    }
}

/// `unit(reverse(v))`: the 24 bits [`unit`] keeps are the reversal of `v`'s low three
/// bytes, so the lookup of its top byte is left out.
#[inline]
fn unit_reversed(v: u32) -> f32 {
    if cfg!(target_arch = "x86_64") {
        let t = &REVERSED_BYTES;
        unit(
            t[0][(v & 0xff) as usize]
                | t[1][((v >> 8) & 0xff) as usize]
                | t[2][((v >> 16) & 0xff) as usize],
        )
    } else {
        unit(v.reverse_bits())
    }
}

/// `REVERSED_BYTES[k][b]`: `b << 8k` with its bits reversed. Bit reversal is linear too: bit
/// `k` goes to bit `31 - k`.
static REVERSED_BYTES: [[u32; 256]; 4] = byte_tables(reversal_columns());

/// The images `1 << (31 - k)` of the bits `1 << k` under bit reversal.
const fn reversal_columns() -> [u32; 32] {
    let mut c = [0u32; 32];
    let mut k = 0;
    while k < 32 {
        c[k] = 1 << (31 - k);
        k += 1;
    }
    c
}

/// A hash-based Owen (nested uniform) scramble of the binary fraction `v` with `seed`
/// (pbrt-v4's `FastOwenScrambler`): bit `k` from the top is flipped by a hash of `seed` and
/// the bits above it, so aligned intervals of length `2^-m` map onto aligned intervals of
/// the same length and nets stay nets. Over uniformly random seeds the top 16 bits of the
/// result are exactly uniform whatever `v` is.
#[inline]
pub fn owen_scramble(v: u32, seed: u32) -> u32 {
    owen_hash(v.reverse_bits(), seed).reverse_bits()
}

/// The hash of [`owen_scramble`] on the reversed bits `r` of a fraction, returning the
/// reversed bits of the scrambled fraction: `owen_scramble(v, s)` is
/// `owen_hash(reverse(v), s)` reversed. Multiplication carries from low bits to high, so on
/// reversed bits each bit of the fraction depends only on the bits above it. Callers that
/// chain scrambles keep the bits reversed in between: bit reversal ([`reverse`]) costs about
/// as much as the hash itself.
#[inline]
fn owen_hash(mut r: u32, seed: u32) -> u32 {
    r ^= r.wrapping_mul(0x3d20_adea);
    r = r.wrapping_add(seed);
    r = r.wrapping_mul((seed >> 16) | 1);
    r ^= r.wrapping_mul(0x0552_6c56);
    r ^= r.wrapping_mul(0x53a2_2864);
    r
}

/// Element `i` of a pseudo-random permutation of `0..n` chosen by `seed` (Kensler 2013,
/// "Correlated multi-jittered sampling": a hash bijection on the next power of two,
/// cycle-walked until it lands below `n`, then rotated by `seed`).
///
/// # Panics
/// In debug builds, if `i >= n`.
pub fn permutation_element(mut i: u32, n: u32, seed: u32) -> u32 {
    debug_assert!(i < n, "permutation index {i} out of 0..{n}");
    let p = seed;
    let mut w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | (p >> 27));
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            break;
        }
    }
    ((u64::from(i) + u64::from(p)) % u64::from(n)) as u32
}

impl Sampler {
    /// The independent stream for sample `sample` of pixel `pixel` (a linear index) under
    /// `seed`: `PixelSamples::new(SamplerKind::Independent, 1).sampler(seed, pixel, sample)`.
    pub fn new(seed: u64, pixel: u64, sample: u64) -> Self {
        PixelSamples::new(SamplerKind::Independent, 1).sampler(seed, pixel, sample)
    }

    /// A random 64-bit hash of the next dimension's (seed, pixel, dimension).
    #[inline]
    fn dimension_hash(&mut self) -> u64 {
        let d = self.dimension;
        self.dimension += 1;
        mix64(self.key ^ u64::from(d).wrapping_mul(0xa076_1d64_78bd_642f))
    }

    /// A uniform 24-bit number from the PCG stream.
    #[inline]
    fn independent(&mut self) -> f32 {
        unit(self.rng.next_u32())
    }

    /// A uniform number in `[0, 1)`: the next dimension of the sample.
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        match self.generator {
            Generator::Independent => self.independent(),
            Generator::Stratified { count, .. } => {
                let h = self.dimension_hash();
                let stratum = permutation_element(self.sample % count, count, h as u32);
                ((stratum as f32 + self.independent()) / count as f32).min(ONE_BELOW)
            }
            Generator::Sobol => {
                // unit(owen_scramble(sobol_0(j), h >> 32)) with j = owen_scramble(sample, h);
                // sobol_0 is a reversal, so the scramble's own first reversal undoes it.
                let h = self.dimension_hash();
                let j = reverse(owen_hash(self.reversed_sample, h as u32));
                unit_reversed(owen_hash(j, (h >> 32) as u32))
            }
        }
    }

    /// A uniform point in `[0, 1)^2`: the next dimension of the sample.
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        match self.generator {
            Generator::Independent => {
                let x = self.independent();
                Vec2::new(x, self.independent())
            }
            Generator::Stratified { count, columns } => {
                let h = self.dimension_hash();
                let cell = permutation_element(self.sample % count, count, h as u32);
                let rows = count / columns;
                let (cx, cy) = (cell % columns, cell / columns);
                let jx = self.independent();
                let jy = self.independent();
                Vec2::new(
                    ((cx as f32 + jx) / columns as f32).min(ONE_BELOW),
                    ((cy as f32 + jy) / rows as f32).min(ONE_BELOW),
                )
            }
            Generator::Sobol => {
                // (unit(owen_scramble(sobol_0(j), g)), unit(owen_scramble(sobol_1(j), g >> 32)))
                // with j = owen_scramble(sample, h), g = mix64(h), the reversals folded away
                // where they cancel.
                let h = self.dimension_hash();
                let j = reverse(owen_hash(self.reversed_sample, h as u32));
                let g = mix64(h);
                let x = owen_hash(j, g as u32);
                let y = owen_hash(sobol_1_reversed(j), (g >> 32) as u32);
                Vec2::new(unit_reversed(x), unit_reversed(y))
            }
        }
    }

    /// Opens the next dimension as [`Sampler::next_1d`] does, without computing its number,
    /// for a caller that would ignore it (a choice with one option): the dimensions after it
    /// get the same numbers as if it had been drawn.
    #[inline]
    pub fn skip_1d(&mut self) {
        self.skip(1);
    }

    /// Opens the next dimension as [`Sampler::next_2d`] does, without computing its point,
    /// for a caller that would ignore it (a pinhole camera's lens sample): the dimensions
    /// after it get the same numbers as if it had been drawn.
    #[inline]
    pub fn skip_2d(&mut self) {
        self.skip(2);
    }

    /// Opens a dimension of `numbers` coordinates without computing them: the PCG stream
    /// moves on by the numbers it would have given (the independent and stratified kinds
    /// draw one per coordinate).
    #[inline]
    fn skip(&mut self, numbers: u64) {
        match self.generator {
            Generator::Independent => self.rng.advance(numbers),
            Generator::Stratified { .. } => {
                self.dimension += 1;
                self.rng.advance(numbers);
            }
            Generator::Sobol => self.dimension += 1,
        }
    }
}

/// Odd constant that spreads a sample index over 64 bits before it is mixed into a seed.
const SAMPLE_MIX: u64 = 0x8cb9_2ba7_2f3d_8dd7;

/// The largest `f32` below 1, where rounding of `(k + u) / n` (or of any rescaling of a
/// uniform number to `[0, 1)`) could otherwise land on 1.
pub const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        for kind in SamplerKind::ALL {
            let set = PixelSamples::new(kind, 16);
            let draw = |sample| {
                let mut s = set.sampler(1, 2, sample);
                (0..8).map(|_| s.next_1d()).collect::<Vec<f32>>()
            };
            let (a, b, c) = (draw(3), draw(3), draw(4));
            assert_eq!(a, b, "{kind}");
            assert_ne!(a, c, "{kind}");
            assert!(a.iter().all(|&x| (0.0..1.0).contains(&x)), "{kind}");
        }
    }

    /// The mean of 10^6 uniforms has standard error 1/sqrt(12 * 10^6) = 2.9e-4; 5 standard
    /// errors (two-sided p ~ 6e-7) bound the test.
    #[test]
    fn uniform_mean() {
        let mut s = Sampler::new(7, 0, 0);
        let n = 1_000_000;
        let mean: f64 = (0..n).map(|_| s.next_1d() as f64).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 5.0 * (1.0f64 / (12.0 * n as f64)).sqrt());
    }

    #[test]
    fn names_round_trip_and_unknown_names_are_named() {
        for kind in SamplerKind::ALL {
            assert_eq!(kind.name().parse::<SamplerKind>(), Ok(kind));
        }
        let err = "halton".parse::<SamplerKind>().unwrap_err();
        assert!(err.to_string().contains("'halton'"), "{err}");
    }

    #[test]
    fn sobol_dimensions_match_their_definitions() {
        // Van der Corput: 0, 1/2, 1/4, 3/4; second dimension: 0, 1/2, 3/4, 1/4.
        let f = |v: u32| f64::from(v) / 2f64.powi(32);
        let d0: Vec<f64> = (0..4).map(|i| f(sobol_0(i))).collect();
        let d1: Vec<f64> = (0..4).map(|i| f(sobol_1(i))).collect();
        assert_eq!(d0, [0.0, 0.5, 0.25, 0.75]);
        assert_eq!(d1, [0.0, 0.5, 0.75, 0.25]);
    }

    /// The tables agree with the direction numbers bit by bit.
    #[test]
    fn sobol_1_tables_match_the_direction_numbers() {
        let direct = |mut i: u32| {
            let (mut v, mut x) = (1u32 << 31, 0);
            while i != 0 {
                if i & 1 == 1 {
                    x ^= v;
                }
                i >>= 1;
                v ^= v >> 1;
            }
            x
        };
        for i in (0..1u32 << 12).chain([u32::MAX, 0xdead_beef, 1 << 31]) {
            assert_eq!(sobol_1(i), direct(i), "{i:#x}");
        }
    }

    /// The Sobol sampler's dimensions are the scrambled points of the module's definition,
    /// computed with the reversals of [`owen_scramble`] spelled out.
    #[test]
    fn sobol_sampler_draws_the_scrambled_points() {
        let set = PixelSamples::new(SamplerKind::Sobol, 64);
        for (pixel, sample) in [(0, 0), (3, 1), (77, 12), (1 << 20, 63), (5, u64::MAX)] {
            let mut s = set.sampler(9, pixel, sample);
            let key = stream_key(9, pixel);
            let i = sample as u32;
            for d in 0..12u64 {
                let h = mix64(key ^ d.wrapping_mul(0xa076_1d64_78bd_642f));
                let j = owen_scramble(i, h as u32);
                if d % 3 == 0 {
                    assert_eq!(
                        s.next_1d(),
                        unit(owen_scramble(sobol_0(j), (h >> 32) as u32))
                    );
                } else {
                    let g = mix64(h);
                    let expected = Vec2::new(
                        unit(owen_scramble(sobol_0(j), g as u32)),
                        unit(owen_scramble(sobol_1(j), (g >> 32) as u32)),
                    );
                    assert_eq!(
                        s.next_2d(),
                        expected,
                        "pixel {pixel} sample {sample} dim {d}"
                    );
                }
            }
        }
    }

    /// The table reversal is `reverse_bits`.
    #[test]
    fn table_reversal_reverses() {
        let mut x = 0x0123_4567u32;
        for _ in 0..10_000 {
            assert_eq!(reverse(x), x.reverse_bits());
            assert_eq!(unit_reversed(x), unit(x.reverse_bits()));
            x = x.wrapping_mul(0x9e37_79b9).wrapping_add(0x7f4a_7c15);
        }
        for k in 0..32 {
            assert_eq!(reverse(1 << k), 1 << (31 - k));
            assert_eq!(unit_reversed(1 << k), unit((1u32 << k).reverse_bits()));
        }
    }

    /// Skipping a 2D dimension leaves every later dimension as drawing it would, for every
    /// kind.
    #[test]
    fn a_skipped_dimension_leaves_the_later_ones_alone() {
        for kind in SamplerKind::ALL {
            let set = PixelSamples::new(kind, 16);
            let (mut drawn, mut skipped) = (set.sampler(4, 9, 5), set.sampler(4, 9, 5));
            drawn.next_2d();
            drawn.next_1d();
            skipped.next_2d();
            skipped.next_1d();
            drawn.next_2d();
            skipped.skip_2d();
            drawn.next_1d();
            skipped.skip_1d();
            for _ in 0..6 {
                assert_eq!(drawn.next_1d(), skipped.next_1d(), "{kind}");
                assert_eq!(drawn.next_2d(), skipped.next_2d(), "{kind}");
            }
        }
    }

    #[test]
    fn permutations_are_permutations() {
        for n in [1, 2, 3, 7, 64, 100, 1000] {
            for seed in [0, 1, 0xdead_beef] {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let p = permutation_element(i, n, seed);
                    assert!(!seen[p as usize], "n {n} seed {seed}: {p} twice");
                    seen[p as usize] = true;
                }
            }
        }
    }

    #[test]
    fn stratified_grid_is_as_square_as_the_count_allows() {
        let columns = |n| PixelSamples::new(SamplerKind::Stratified, n).columns;
        assert_eq!(columns(256), 16);
        assert_eq!(columns(12), 3);
        assert_eq!(columns(7), 1);
        assert_eq!(columns(u32::MAX), 65535);
    }
}
