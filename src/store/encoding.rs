//! The stored form of a measurement: its typed values, exact to the bit, compressed.
//!
//! A measurement is stored as the values it was read as, not as the JSON text it was posted in,
//! so that nothing parses or validates it again on the way in, and its replay gets the very
//! same numbers. Layout (little-endian), then deflated as a whole:
//!
//! ```text
//! u8 format (1) | u8 status (1 completed, 2 aborted) | u64 cycle
//! completed: f64 cycle_time_s | u8 duty (1 traces, 2 mean squares)
//!   traces:       signal timestamps | u32 axes, signal per axis (torque) | u32 axes, signal... (velocity)
//!   mean squares: floats mean_sq_torque | floats mean_sq_velocity
//! aborted:   u32 bytes, UTF-8 reason
//! both:      u8 readings present | floats motor_temperature_c
//! floats:    u32 count | f64 each
//! signal:    u32 count | u8 mode
//!   mode 0:  f64 each
//!   mode 1:  u8 d | zigzag LEB128 varints of m_i − m_{i−1} (m_{−1} = 0), each value being
//!            exactly m_i / 10^d
//!   mode 2:  the same, differenced twice (smooth signals)
//! ```
//!
//! A PLC writes its samples with a few decimals: a sample `v` that is exactly the f64 nearest to
//! `m / 10^d` for a whole `m` (|m| < 2^53) is stored as `m`, and consecutive samples of a smooth
//! signal differ by little, so their differences (or the differences of those) take one or two
//! bytes instead of eight. Each
//! signal takes that form only if every one of its samples comes back bit for bit (checked when
//! it is encoded); otherwise its samples are stored as they are.

use std::io::Read;

use crate::model::SampledTrace;
use crate::session::{MeasuredDuty, Measurement};

/// The layout above.
const FORMAT: u8 = 1;
/// Most decimals of the scaled-integer form of a signal.
const MAX_DECIMALS: u32 = 9;
/// Scaled integers stay below 2^53, where every integer is an f64.
const MAX_SCALED: f64 = 9_007_199_254_740_992.0;
/// The fastest deflate: the bytes are mostly small varints already, and a slower level costs
/// more CPU per post than it saves of storage.
const COMPRESSION: u32 = 1;

/// Why stored bytes are not a measurement.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("stored measurement unreadable: {0}")]
pub struct DecodeError(String);

/// The stored form of `measurement`.
pub fn encode(measurement: &Measurement) -> Vec<u8> {
    let mut out = Vec::with_capacity(256);
    out.push(FORMAT);
    match measurement {
        Measurement::Completed {
            cycle,
            cycle_time_s,
            duty,
            motor_temperature_c,
        } => {
            out.push(1);
            out.extend_from_slice(&cycle.to_le_bytes());
            out.extend_from_slice(&cycle_time_s.to_le_bytes());
            match duty {
                MeasuredDuty::Traces(trace) => {
                    out.push(1);
                    signal(&mut out, &trace.timestamps);
                    for axes in [&trace.torque, &trace.velocity] {
                        count(&mut out, axes.len());
                        for axis in axes {
                            signal(&mut out, axis);
                        }
                    }
                }
                MeasuredDuty::MeanSquares {
                    mean_sq_torque,
                    mean_sq_velocity,
                } => {
                    out.push(2);
                    floats(&mut out, mean_sq_torque);
                    floats(&mut out, mean_sq_velocity);
                }
            }
            readings(&mut out, motor_temperature_c);
        }
        Measurement::Aborted {
            cycle,
            reason,
            motor_temperature_c,
        } => {
            out.push(2);
            out.extend_from_slice(&cycle.to_le_bytes());
            count(&mut out, reason.len());
            out.extend_from_slice(reason.as_bytes());
            readings(&mut out, motor_temperature_c);
        }
    }
    deflate(&out)
}

thread_local! {
    /// One compressor per thread, reset between measurements: a new one allocates and clears
    /// some 300 KB of tables, which cost more than compressing a mean-squares measurement.
    static COMPRESSOR: std::cell::RefCell<flate2::Compress> =
        std::cell::RefCell::new(flate2::Compress::new(flate2::Compression::new(COMPRESSION), false));
}

/// `raw` as one raw deflate stream.
fn deflate(raw: &[u8]) -> Vec<u8> {
    COMPRESSOR.with_borrow_mut(|compressor| {
        compressor.reset();
        let mut deflated = Vec::with_capacity(raw.len() / 2 + 64);
        loop {
            let read = compressor.total_in() as usize;
            let status = compressor
                .compress_vec(&raw[read..], &mut deflated, flate2::FlushCompress::Finish)
                .expect("deflate into memory");
            if status == flate2::Status::StreamEnd {
                break;
            }
            // The output was full: room for the rest.
            deflated.reserve(deflated.capacity().max(64));
        }
        deflated
    })
}

/// The measurement stored as `bytes` by [`encode`].
pub fn decode(bytes: &[u8]) -> Result<Measurement, DecodeError> {
    let mut raw = Vec::with_capacity(bytes.len() * 4);
    flate2::read::DeflateDecoder::new(bytes)
        .read_to_end(&mut raw)
        .map_err(|err| DecodeError(format!("inflate: {err}")))?;
    let mut reader = Reader { bytes: &raw, at: 0 };
    let format = reader.u8()?;
    if format != FORMAT {
        return Err(DecodeError(format!("unknown format {format}")));
    }
    let measurement = match reader.u8()? {
        1 => {
            let cycle = reader.u64()?;
            let cycle_time_s = reader.f64()?;
            let duty = match reader.u8()? {
                1 => {
                    let timestamps = reader.signal()?;
                    let mut signals = [Vec::new(), Vec::new()];
                    for axes in &mut signals {
                        let count = reader.count()?;
                        for _ in 0..count {
                            axes.push(reader.signal()?);
                        }
                    }
                    let [torque, velocity] = signals;
                    MeasuredDuty::Traces(SampledTrace {
                        timestamps,
                        torque,
                        velocity,
                    })
                }
                2 => MeasuredDuty::MeanSquares {
                    mean_sq_torque: reader.floats()?,
                    mean_sq_velocity: reader.floats()?,
                },
                other => return Err(DecodeError(format!("unknown duty {other}"))),
            };
            Measurement::Completed {
                cycle,
                cycle_time_s,
                duty,
                motor_temperature_c: reader.readings()?,
            }
        }
        2 => {
            let cycle = reader.u64()?;
            let length = reader.count()?;
            let reason = String::from_utf8(reader.take(length)?.to_vec())
                .map_err(|err| DecodeError(format!("reason: {err}")))?;
            Measurement::Aborted {
                cycle,
                reason,
                motor_temperature_c: reader.readings()?,
            }
        }
        other => return Err(DecodeError(format!("unknown status {other}"))),
    };
    if reader.at != raw.len() {
        return Err(DecodeError(format!(
            "{} bytes after the measurement",
            raw.len() - reader.at
        )));
    }
    Ok(measurement)
}

fn count(out: &mut Vec<u8>, n: usize) {
    // Bodies are bounded far below 4 GiB by the request limit.
    out.extend_from_slice(&(n as u32).to_le_bytes());
}

fn floats(out: &mut Vec<u8>, values: &[f64]) {
    count(out, values.len());
    for value in values {
        out.extend_from_slice(&value.to_le_bytes());
    }
}

fn readings(out: &mut Vec<u8>, readings: &Option<Vec<f64>>) {
    match readings {
        Some(values) => {
            out.push(1);
            floats(out, values);
        }
        None => out.push(0),
    }
}

/// 10^d for d in [0, MAX_DECIMALS], exact in f64.
fn scale(decimals: u32) -> f64 {
    const POWERS: [f64; MAX_DECIMALS as usize + 1] =
        [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];
    POWERS[decimals as usize]
}

/// `value` as m / 10^d, if it comes back bit for bit (as the decoder computes it).
fn scaled(value: f64, decimals: u32) -> Option<i64> {
    let power = scale(decimals);
    let m = (value * power).round();
    if !(m.is_finite() && m.abs() < MAX_SCALED) {
        return None;
    }
    let m = m as i64;
    ((m as f64 / power).to_bits() == value.to_bits()).then_some(m)
}

/// The fewest decimals at which every value of `values` is a scaled integer, with those
/// integers, if any.
fn scaled_all(values: &[f64]) -> Option<(u32, Vec<i64>)> {
    let mut decimals = 0;
    for &value in values {
        while scaled(value, decimals).is_none() {
            if decimals == MAX_DECIMALS {
                return None;
            }
            decimals += 1;
        }
    }
    // A value exact at fewer decimals is exact at more in exact arithmetic; check in f64.
    let integers = values
        .iter()
        .map(|&value| scaled(value, decimals))
        .collect::<Option<Vec<i64>>>()?;
    Some((decimals, integers))
}

/// Differences of consecutive values, the first from 0.
fn differences(values: &[i64]) -> Vec<i64> {
    let mut previous = 0i64;
    values
        .iter()
        .map(|&value| {
            let difference = value.wrapping_sub(previous);
            previous = value;
            difference
        })
        .collect()
}

/// Bytes of the varints of `values`.
fn varint_bytes(values: &[i64]) -> usize {
    values
        .iter()
        .map(|&value| (64 - zigzag(value).leading_zeros()).div_ceil(7).max(1) as usize)
        .sum()
}

/// A signal: its scaled integers, differenced once (mode 1) or twice (mode 2, for smooth
/// signals), whichever is shorter; its raw f64 (mode 0) when it has no exact decimal form.
fn signal(out: &mut Vec<u8>, values: &[f64]) {
    count(out, values.len());
    let Some((decimals, integers)) = scaled_all(values) else {
        out.push(0);
        for value in values {
            out.extend_from_slice(&value.to_le_bytes());
        }
        return;
    };
    let once = differences(&integers);
    let twice = differences(&once);
    let (mode, chosen) = if varint_bytes(&twice) < varint_bytes(&once) {
        (2, twice)
    } else {
        (1, once)
    };
    out.push(mode);
    out.push(decimals as u8);
    for value in chosen {
        varint(out, zigzag(value));
    }
}

fn zigzag(n: i64) -> u64 {
    ((n << 1) ^ (n >> 63)) as u64
}

fn unzigzag(n: u64) -> i64 {
    ((n >> 1) as i64) ^ -((n & 1) as i64)
}

fn varint(out: &mut Vec<u8>, mut n: u64) {
    while n >= 0x80 {
        out.push((n as u8) | 0x80);
        n >>= 7;
    }
    out.push(n as u8);
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], DecodeError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|end| *end <= self.bytes.len())
            .ok_or_else(|| DecodeError(format!("cut short at byte {}", self.at)))?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn u8(&mut self) -> Result<u8, DecodeError> {
        Ok(self.take(1)?[0])
    }

    fn u64(&mut self) -> Result<u64, DecodeError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }

    fn f64(&mut self) -> Result<f64, DecodeError> {
        Ok(f64::from_bits(self.u64()?))
    }

    fn count(&mut self) -> Result<usize, DecodeError> {
        let n = u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes"));
        let n = n as usize;
        // Every counted item takes at least a byte: a count beyond the bytes left is corrupt,
        // and must not reserve memory for it.
        if n > self.bytes.len() - self.at {
            return Err(DecodeError(format!("count {n} beyond the data")));
        }
        Ok(n)
    }

    fn floats(&mut self) -> Result<Vec<f64>, DecodeError> {
        let n = self.count()?;
        (0..n).map(|_| self.f64()).collect()
    }

    fn readings(&mut self) -> Result<Option<Vec<f64>>, DecodeError> {
        match self.u8()? {
            0 => Ok(None),
            1 => Ok(Some(self.floats()?)),
            other => Err(DecodeError(format!("unknown readings flag {other}"))),
        }
    }

    fn varint(&mut self) -> Result<u64, DecodeError> {
        let mut n = 0u64;
        for shift in (0..64).step_by(7) {
            let byte = self.u8()?;
            n |= u64::from(byte & 0x7f) << shift;
            if byte & 0x80 == 0 {
                return Ok(n);
            }
        }
        Err(DecodeError("varint over 64 bits".to_owned()))
    }

    fn signal(&mut self) -> Result<Vec<f64>, DecodeError> {
        let n = self.count()?;
        match self.u8()? {
            0 => (0..n).map(|_| self.f64()).collect(),
            mode @ (1 | 2) => {
                let decimals = u32::from(self.u8()?);
                if decimals > MAX_DECIMALS {
                    return Err(DecodeError(format!("{decimals} decimals")));
                }
                let power = scale(decimals);
                let mut values = Vec::with_capacity(n);
                for _ in 0..n {
                    values.push(unzigzag(self.varint()?));
                }
                for _ in 0..mode {
                    let mut sum = 0i64;
                    for value in &mut values {
                        sum = sum.wrapping_add(*value);
                        *value = sum;
                    }
                }
                Ok(values.into_iter().map(|m| m as f64 / power).collect())
            }
            other => Err(DecodeError(format!("unknown signal mode {other}"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits(measurement: &Measurement) -> Vec<u64> {
        let mut out = Vec::new();
        let json = serde_json::to_value(measurement).unwrap();
        fn walk(value: &serde_json::Value, out: &mut Vec<u64>) {
            match value {
                serde_json::Value::Number(n) => out.push(n.as_f64().unwrap().to_bits()),
                serde_json::Value::Array(items) => items.iter().for_each(|i| walk(i, out)),
                serde_json::Value::Object(members) => members.values().for_each(|i| walk(i, out)),
                _ => {}
            }
        }
        walk(&json, &mut out);
        out
    }

    /// Marsaglia's xorshift64 from `seed`: the tests' seeded bits.
    fn xorshift(mut state: u64) -> impl FnMut() -> u64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        }
    }

    #[test]
    fn every_value_comes_back_bit_for_bit() {
        // Seeded: decimals as a PLC writes them, and values that are no short decimal at all.
        let mut draw = xorshift(0x2545_f491_4f6c_dd1d);
        let mut next = || (draw() >> 11) as f64 / (1u64 << 53) as f64;
        let n = 500;
        let timestamps: Vec<f64> = (0..n).map(|i| f64::from(i) * 0.0005).collect();
        let decimal: Vec<f64> = (0..n)
            .map(|_| ((next() - 0.5) * 200_000.0).round() / 1000.0)
            .collect();
        let raw: Vec<f64> = (0..n).map(|_| (next() - 0.5) * 1e3).collect();
        let odd = vec![-0.0, 0.0, 1e300, -5e-324, 0.1 + 0.2, 123_456_789.123];
        let measurement = Measurement::Completed {
            cycle: 42,
            cycle_time_s: 0.2495,
            duty: MeasuredDuty::Traces(SampledTrace {
                timestamps: timestamps.clone(),
                torque: vec![decimal.clone(), raw.clone(), odd.clone()],
                velocity: vec![raw, decimal, timestamps],
            }),
            motor_temperature_c: Some(vec![41.5, 39.25]),
        };
        let stored = encode(&measurement);
        let back = decode(&stored).unwrap();
        assert_eq!(bits(&back), bits(&measurement));
        assert_eq!(back, measurement);
        let aborted = Measurement::Aborted {
            cycle: 7,
            reason: "arrêt d'urgence".to_owned(),
            motor_temperature_c: None,
        };
        assert_eq!(decode(&encode(&aborted)).unwrap(), aborted);
        let squares = Measurement::Completed {
            cycle: 1,
            cycle_time_s: 3.1,
            duty: MeasuredDuty::MeanSquares {
                mean_sq_torque: vec![420.0, 0.1 + 0.2],
                mean_sq_velocity: vec![3.1, -0.0],
            },
            motor_temperature_c: None,
        };
        assert_eq!(bits(&decode(&encode(&squares)).unwrap()), bits(&squares));
    }

    #[test]
    fn three_decimal_traces_take_a_fraction_of_their_json() {
        let n = 4000;
        let timestamps: Vec<f64> = (0..n)
            .map(|i| (f64::from(i) * 0.0005 * 1e6).round() / 1e6)
            .collect();
        let axis = |k: f64| -> Vec<f64> {
            (0..n)
                .map(|i| (k * 40.0 * (f64::from(i) * 0.003 * k).sin() * 1000.0).round() / 1000.0)
                .collect()
        };
        let measurement = Measurement::Completed {
            cycle: 1,
            cycle_time_s: timestamps[n as usize - 1],
            duty: MeasuredDuty::Traces(SampledTrace {
                timestamps,
                torque: (1..=6).map(|k| axis(f64::from(k))).collect(),
                velocity: (1..=6).map(|k| axis(0.1 * f64::from(k))).collect(),
            }),
            motor_temperature_c: None,
        };
        let json = serde_json::to_vec(&measurement).unwrap().len();
        let stored = encode(&measurement).len();
        assert!(
            stored * 4 < json,
            "{stored} bytes stored for {json} of JSON"
        );
        assert_eq!(decode(&encode(&measurement)).unwrap(), measurement);
    }

    #[test]
    fn the_reused_compressor_starts_every_measurement_afresh() {
        // Incompressible raw values make the stream outgrow its first buffer.
        let mut draw = xorshift(0x9e37_79b9_7f4a_7c15);
        let mut next = || f64::from_bits((draw() >> 2) | 0x3ff0_0000_0000_0000);
        let big = Measurement::Completed {
            cycle: 3,
            cycle_time_s: 1.5,
            duty: MeasuredDuty::Traces(SampledTrace {
                timestamps: (0..2000).map(|i| f64::from(i) * 0.001).collect(),
                torque: vec![(0..2000).map(|_| next()).collect()],
                velocity: vec![(0..2000).map(|_| next()).collect()],
            }),
            motor_temperature_c: None,
        };
        let small = Measurement::Aborted {
            cycle: 4,
            reason: "door opened".to_owned(),
            motor_temperature_c: Some(vec![40.0]),
        };
        let first = encode(&small);
        let big_stored = encode(&big);
        assert!(big_stored.len() > 30_000, "{} bytes", big_stored.len());
        assert_eq!(decode(&big_stored).unwrap(), big);
        // The same bytes after another stream, and the same as a compressor of its own makes.
        assert_eq!(encode(&small), first);
        let again = std::thread::spawn(move || encode(&small)).join().unwrap();
        assert_eq!(again, first);
        assert_eq!(encode(&big), big_stored);
    }

    #[test]
    fn corrupt_bytes_are_an_error_not_a_panic() {
        let stored = encode(&Measurement::Aborted {
            cycle: 1,
            reason: "x".to_owned(),
            motor_temperature_c: None,
        });
        assert!(decode(&stored[..stored.len() / 2]).is_err());
        assert!(decode(b"not deflate").is_err());
    }
}
