//! An in-memory embedding cache keyed by (encoder identity, text).

use std::collections::HashMap;
use std::sync::{Mutex, PoisonError};

use super::{Embeddings, TextEncoder, TextError};

/// Remembers embeddings so that recurring texts (object labels) are encoded once. Entries are
/// keyed by the encoder's [`TextEncoder::identity`] and the exact text; when more than
/// `capacity` entries are held, the least recently used go first. Safe to share between threads.
pub struct EmbeddingCache {
    capacity: usize,
    state: Mutex<CacheState>,
}

/// Hit and miss counts since the cache was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CacheStats {
    /// Texts served from the cache.
    pub hits: u64,
    /// Texts that had to be encoded.
    pub misses: u64,
    /// Entries held now.
    pub entries: usize,
}

#[derive(Default)]
struct CacheState {
    by_model: HashMap<String, HashMap<String, Entry>>,
    entries: usize,
    clock: u64,
    hits: u64,
    misses: u64,
}

struct Entry {
    vector: Vec<f32>,
    truncated: bool,
    unknown_tokens: usize,
    last_used: u64,
}

impl EmbeddingCache {
    /// A cache holding at most `capacity` embeddings (at least one).
    pub fn new(capacity: usize) -> Self {
        Self { capacity: capacity.max(1), state: Mutex::new(CacheState::default()) }
    }

    /// Embeds `texts` with `encoder`, encoding only the texts not cached yet (in one batch).
    pub fn embed(&self, encoder: &dyn TextEncoder, texts: &[&str]) -> Result<Embeddings, TextError> {
        let identity = encoder.identity();
        let mut missing: Vec<&str> = {
            let state = self.lock();
            let cached = state.by_model.get(identity);
            texts.iter().copied().filter(|text| cached.is_none_or(|cached| !cached.contains_key(*text))).collect()
        };
        missing.sort_unstable();
        missing.dedup();
        let encoded = if missing.is_empty() { None } else { Some(encoder.embed(&missing)?) };

        let mut state = self.lock();
        let state = &mut *state;
        state.misses += missing.len() as u64;
        state.hits += (texts.len() - missing.len()) as u64;
        state.clock += 1;
        let now = state.clock;
        let mut result = Embeddings::empty(encoder.dim());
        let cached = state.by_model.entry(identity.to_string()).or_default();
        if let Some(encoded) = &encoded {
            for (index, text) in missing.iter().enumerate() {
                let entry = Entry {
                    vector: encoded.row(index).to_vec(),
                    truncated: encoded.truncated(index),
                    unknown_tokens: encoded.unknown_tokens(index),
                    last_used: now,
                };
                if cached.insert(text.to_string(), entry).is_none() {
                    state.entries += 1;
                }
            }
        }
        for text in texts {
            // Present: inserted above or found before, and nothing is evicted until the end.
            if let Some(entry) = cached.get_mut(*text) {
                entry.last_used = now;
                result.push(&entry.vector, entry.truncated, entry.unknown_tokens);
            }
        }
        state.evict_down_to(self.capacity);
        Ok(result)
    }

    /// Hit and miss counts and the current number of entries.
    pub fn stats(&self) -> CacheStats {
        let state = self.lock();
        CacheStats { hits: state.hits, misses: state.misses, entries: state.entries }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, CacheState> {
        // Every update leaves the state consistent, so a poisoned lock is still usable.
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl CacheState {
    /// Drops least recently used entries until at most `capacity` remain.
    fn evict_down_to(&mut self, capacity: usize) {
        while self.entries > capacity {
            let oldest = self
                .by_model
                .iter()
                .flat_map(|(model, texts)| texts.iter().map(move |(text, entry)| (entry.last_used, model, text)))
                .min_by_key(|&(last_used, _, _)| last_used)
                .map(|(_, model, text)| (model.clone(), text.clone()));
            let Some((model, text)) = oldest else { return };
            if let Some(texts) = self.by_model.get_mut(&model) {
                texts.remove(&text);
                if texts.is_empty() {
                    self.by_model.remove(&model);
                }
            }
            self.entries -= 1;
        }
    }
}
