//! Mutations of valid inputs: byte edits, number and word swaps that keep the structure, splices
//! of two inputs, repeated blocks that grow an input past its parser's limits.

use crate::rng::Rng;

/// Numbers that break parsers: extremes of every integer width, float edge cases, signs.
pub const INTERESTING_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-0.0",
    "1",
    "-1",
    "2",
    "255",
    "256",
    "65535",
    "65536",
    "2147483647",
    "-2147483648",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "5e-324",
    "1e-320",
    "0.0000001",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "1e6",
    "1000",
    "0.5",
    "99999999999999999999999999999",
];

/// Bytes with a meaning in the text formats the workspace reads.
const INTERESTING_BYTES: &[u8] = b"\0\xff\x7f\x80\"'[]{}=,.:-+e\n\r\t #\\";

/// Integers with a meaning in binary headers (sizes, rates, counts), written little-endian.
const INTERESTING_INTEGERS: &[u32] = &[
    0,
    1,
    2,
    3,
    8,
    16,
    24,
    32,
    64,
    0xfffe,
    0xffff,
    0x1_0000,
    8_000,
    16_000,
    44_100,
    0x7fff_ffff,
    0x8000_0000,
    u32::MAX,
];

/// Applies stacked random mutations to inputs, drawing replacement words from a corpus.
#[derive(Debug, Clone)]
pub struct Mutator {
    corpus: Vec<Vec<u8>>,
    words: Vec<Vec<u8>>,
    max_len: usize,
}

impl Mutator {
    /// A mutator over `corpus` (spliced in, and the source of replacement words) whose results
    /// are at most `max_len` bytes.
    pub fn new(corpus: Vec<Vec<u8>>, max_len: usize) -> Mutator {
        let mut words: Vec<Vec<u8>> = corpus.iter().flat_map(|input| words_of(input)).collect();
        words.sort();
        words.dedup();
        words.extend([b"true".to_vec(), b"false".to_vec(), b"null".to_vec(), b"nan".to_vec()]);
        Mutator { corpus, words, max_len }
    }

    /// `input` after 0 to 6 random mutations (none one time in 16, so the input itself is also
    /// tried).
    pub fn mutate(&self, rng: &mut Rng, input: &[u8]) -> Vec<u8> {
        let mut data = input.to_vec();
        let rounds = if rng.one_in(16) { 0 } else { 1 + rng.below(6) };
        for _ in 0..rounds {
            self.mutate_once(rng, &mut data);
            data.truncate(self.max_len);
        }
        data
    }

    fn mutate_once(&self, rng: &mut Rng, data: &mut Vec<u8>) {
        match rng.below(12) {
            0 => flip_bit(rng, data),
            1 => set_byte(rng, data),
            2 => delete_range(rng, data),
            3 => repeat_range(rng, data, self.max_len),
            4 => insert_bytes(rng, data),
            5 | 6 => replace_token(rng, data, is_number_byte, |rng| rng.pick(INTERESTING_NUMBERS).as_bytes().to_vec()),
            7 => replace_token(rng, data, is_word_byte, |rng| rng.pick(&self.words).clone()),
            8 => self.splice(rng, data),
            9 => data.truncate(rng.below(data.len() + 1)),
            _ => write_integer(rng, data),
        }
    }

    /// Replaces the tail of `data` after a random point with the tail of a corpus input.
    fn splice(&self, rng: &mut Rng, data: &mut Vec<u8>) {
        let other = rng.pick(&self.corpus);
        let cut = rng.below(data.len() + 1);
        data.truncate(cut);
        data.extend_from_slice(&other[rng.below(other.len() + 1)..]);
    }
}

fn is_number_byte(byte: u8) -> bool {
    byte.is_ascii_digit() || matches!(byte, b'.' | b'-' | b'+' | b'e' | b'E')
}

fn is_word_byte(byte: u8) -> bool {
    byte.is_ascii_alphabetic() || byte == b'_'
}

/// The distinct runs of letters and underscores of at least two bytes.
fn words_of(input: &[u8]) -> Vec<Vec<u8>> {
    input.split(|&byte| !is_word_byte(byte)).filter(|word| word.len() >= 2).map(<[u8]>::to_vec).collect()
}

fn flip_bit(rng: &mut Rng, data: &mut [u8]) {
    if !data.is_empty() {
        let at = rng.below(data.len());
        data[at] ^= 1 << rng.below(8);
    }
}

fn set_byte(rng: &mut Rng, data: &mut [u8]) {
    if !data.is_empty() {
        let at = rng.below(data.len());
        data[at] = *rng.pick(INTERESTING_BYTES);
    }
}

/// A random range of up to 64 bytes (or, one time in 8, up to the whole input).
fn random_range(rng: &mut Rng, len: usize) -> std::ops::Range<usize> {
    let start = rng.below(len + 1);
    let longest = if rng.one_in(8) { len - start } else { (len - start).min(64) };
    start..start + rng.below(longest + 1)
}

fn delete_range(rng: &mut Rng, data: &mut Vec<u8>) {
    let range = random_range(rng, data.len());
    data.drain(range);
}

/// Inserts copies of a random range right after it: a few, or (one time in 8) enough to reach
/// about `max_len`, so inputs over their parser's limits are tried too.
fn repeat_range(rng: &mut Rng, data: &mut Vec<u8>, max_len: usize) {
    let range = random_range(rng, data.len());
    if range.is_empty() {
        return;
    }
    let block = data[range.clone()].to_vec();
    let room = max_len.saturating_sub(data.len()) / block.len();
    let copies = if rng.one_in(8) { room } else { (1 + rng.below(16)).min(room) };
    let repeated: Vec<u8> = block.iter().copied().cycle().take(block.len() * copies).collect();
    data.splice(range.end..range.end, repeated);
}

fn insert_bytes(rng: &mut Rng, data: &mut Vec<u8>) {
    let at = rng.below(data.len() + 1);
    let len = 1 + rng.below(16);
    let bytes = rng.bytes(len);
    data.splice(at..at, bytes);
}

/// Replaces the token around a random byte of the kind `in_token` with `replacement`.
fn replace_token(
    rng: &mut Rng,
    data: &mut Vec<u8>,
    in_token: fn(u8) -> bool,
    replacement: impl FnOnce(&mut Rng) -> Vec<u8>,
) {
    let positions: Vec<usize> = (0..data.len()).filter(|&i| in_token(data[i])).collect();
    if positions.is_empty() {
        return;
    }
    let at = *rng.pick(&positions);
    let start = (0..at).rev().take_while(|&i| in_token(data[i])).last().unwrap_or(at);
    let end = (at..data.len()).find(|&i| !in_token(data[i])).unwrap_or(data.len());
    let new = replacement(rng);
    data.splice(start..end, new);
}

/// Overwrites 2 or 4 bytes at a random offset with an interesting little-endian integer.
fn write_integer(rng: &mut Rng, data: &mut [u8]) {
    let value = *rng.pick(INTERESTING_INTEGERS);
    let width = if rng.one_in(2) { 2 } else { 4 };
    if data.len() >= width {
        let at = rng.below(data.len() - width + 1);
        data[at..at + width].copy_from_slice(&value.to_le_bytes()[..width]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corpus() -> Vec<Vec<u8>> {
        vec![
            b"name = \"cup\"\nradius = 0.05\nposition = [0.5, -0.25]\n".to_vec(),
            b"[[step]]\ndo = \"confirm\"\n".to_vec(),
        ]
    }

    #[test]
    fn mutations_are_deterministic_from_the_seed_and_bounded_in_length() {
        let mutator = Mutator::new(corpus(), 300);
        let run = |seed| {
            let mut rng = Rng::new(seed);
            (0..500).map(|i| mutator.mutate(&mut rng, &corpus()[i % 2])).collect::<Vec<_>>()
        };
        let first = run(3);
        assert_eq!(first, run(3));
        assert!(first.iter().all(|input| input.len() <= 300));
        assert!(first.iter().any(|input| input.len() == 300), "some mutation grows an input to the limit");
    }

    #[test]
    fn a_number_is_replaced_as_a_whole_token() {
        let mut rng = Rng::new(5);
        let mut data = b"radius = 0.05".to_vec();
        replace_token(&mut rng, &mut data, is_number_byte, |_| b"1e308".to_vec());
        assert_eq!(data, b"radius = 1e308");
    }

    #[test]
    fn words_come_from_the_corpus() {
        let mutator = Mutator::new(corpus(), 100);
        assert!(mutator.words.contains(&b"radius".to_vec()) && mutator.words.contains(&b"step".to_vec()));
    }
}
