//! [`PlanTokenizer`]: the `tokenizers` byte-level BPE with the sample format's special tokens.
//!
//! Either a Hugging Face `tokenizer.json` (GPT-2's byte-level BPE; `<SEP>`, `<BOS>` and
//! `<EOS>` are added when missing) or a byte-level BPE trained on the training texts, which
//! needs far fewer tokens per plan than GPT-2's English vocabulary and so generates faster.
//! Special tokens absorb the white space around them, so `goal <BOS> 0.GotoLocation(sink)`
//! encodes exactly as its parts do.

use std::path::Path;

use tokenizers::models::bpe::{BpeTrainerBuilder, BPE};
use tokenizers::models::TrainerWrapper;
use tokenizers::pre_tokenizers::byte_level::ByteLevel;
use tokenizers::{AddedToken, Tokenizer};

use super::Error;

/// Separates the goal from the context.
pub const SEP: &str = "<SEP>";
/// Begins the plan.
pub const BOS: &str = "<BOS>";
/// Ends the plan.
pub const EOS: &str = "<EOS>";

fn special(token: &str) -> AddedToken {
    AddedToken::from(token, true).lstrip(true).rstrip(true)
}

fn tok_err(e: impl std::fmt::Display) -> Error {
    Error::Tokenizer(e.to_string())
}

/// A tokenizer that knows the sample format's special tokens.
#[derive(Clone)]
pub struct PlanTokenizer {
    inner: Tokenizer,
    sep: u32,
    bos: u32,
    eos: u32,
    native: bool,
}

impl std::fmt::Debug for PlanTokenizer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanTokenizer")
            .field("vocab_size", &self.vocab_size())
            .field("sep", &self.sep)
            .field("bos", &self.bos)
            .field("eos", &self.eos)
            .finish()
    }
}

impl PlanTokenizer {
    /// Wraps a tokenizer, adding `<SEP>`, `<BOS>`, `<EOS>` (and `extra_specials`) if missing.
    pub fn from_tokenizer(mut inner: Tokenizer, extra_specials: &[String]) -> Result<Self, Error> {
        let mut wanted: Vec<AddedToken> = [SEP, BOS, EOS].iter().map(|t| special(t)).collect();
        wanted.extend(extra_specials.iter().map(|t| special(t)));
        let missing: Vec<AddedToken> = wanted
            .into_iter()
            .filter(|t| inner.token_to_id(&t.content).is_none())
            .collect();
        let native = [SEP, BOS, EOS]
            .iter()
            .all(|t| missing.iter().all(|m| m.content != *t));
        if !missing.is_empty() {
            inner.add_special_tokens(&missing);
        }
        let id = |t: &str| {
            inner
                .token_to_id(t)
                .ok_or_else(|| Error::Tokenizer(format!("no id for {t}")))
        };
        Ok(PlanTokenizer {
            sep: id(SEP)?,
            bos: id(BOS)?,
            eos: id(EOS)?,
            native,
            inner,
        })
    }

    /// With `tokens` added as whole tokens of the vocabulary (not special: they decode
    /// as text), where missing: the goal language's predicates (`inReceptacle(`), so a
    /// goal costs a few tokens. Their embeddings start untrained.
    pub fn with_added_tokens(mut self, tokens: &[String]) -> Self {
        let missing: Vec<AddedToken> = tokens
            .iter()
            .filter(|t| self.inner.token_to_id(t).is_none())
            .map(|t| AddedToken::from(t.clone(), false).normalized(false))
            .collect();
        if !missing.is_empty() {
            self.inner.add_tokens(&missing);
        }
        self
    }

    /// Loads a `tokenizer.json`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let inner = Tokenizer::from_file(path)
            .map_err(|e| Error::Tokenizer(format!("{}: {e}", path.display())))?;
        Self::from_tokenizer(inner, &[])
    }

    /// Trains a byte-level BPE of about `vocab_size` tokens on `texts`; the special tokens
    /// (`<SEP>`, `<BOS>`, `<EOS>`, then `extra_specials`, e.g. the Graph2NL symbols) get
    /// the first ids. Deterministic for the same texts.
    pub fn train<I, S>(
        texts: I,
        vocab_size: usize,
        extra_specials: &[String],
    ) -> Result<Self, Error>
    where
        I: Iterator<Item = S> + Send,
        S: AsRef<str> + Send,
    {
        let mut specials: Vec<AddedToken> = [SEP, BOS, EOS].iter().map(|t| special(t)).collect();
        specials.extend(extra_specials.iter().map(|t| special(t)));
        let trainer = BpeTrainerBuilder::new()
            .show_progress(false)
            .vocab_size(vocab_size)
            .min_frequency(2)
            .special_tokens(specials)
            .initial_alphabet(ByteLevel::alphabet().into_iter().collect())
            .build();
        let mut trainer = TrainerWrapper::from(trainer);
        let mut inner = Tokenizer::new(BPE::default());
        inner.with_pre_tokenizer(Some(ByteLevel::default().add_prefix_space(false)));
        inner.with_post_processor(Some(ByteLevel::default().add_prefix_space(false)));
        inner.with_decoder(Some(ByteLevel::default().add_prefix_space(false)));
        inner.train(&mut trainer, texts).map_err(tok_err)?;
        Self::from_tokenizer(inner, extra_specials)
    }

    /// Saves `tokenizer.json` (through a temporary file).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let text = self.inner.to_string(false).map_err(tok_err)?;
        super::write_atomic(path, text.as_bytes())
    }

    /// Token ids of `text`; special tokens in it are recognised.
    pub fn encode(&self, text: &str) -> Result<Vec<u32>, Error> {
        Ok(self
            .inner
            .encode_fast(text, false)
            .map_err(tok_err)?
            .get_ids()
            .to_vec())
    }

    /// Text of `ids`, with or without the special tokens.
    pub fn decode(&self, ids: &[u32], skip_special: bool) -> Result<String, Error> {
        self.inner.decode(ids, skip_special).map_err(tok_err)
    }

    /// The text each id decodes to on its own (special tokens give their content), indexed
    /// by id up to `len`; for constrained decoding.
    pub fn token_texts(&self, len: usize) -> Vec<Option<String>> {
        (0..len as u32)
            .map(|id| {
                if self.is_special(id) {
                    self.inner.id_to_token(id)
                } else {
                    self.inner.decode(&[id], false).ok()
                }
            })
            .collect()
    }

    /// Whether `id` is an added special token.
    pub fn is_special(&self, id: u32) -> bool {
        self.inner
            .get_added_tokens_decoder()
            .get(&id)
            .is_some_and(|t| t.special)
    }

    /// Vocabulary size with the added tokens.
    pub fn vocab_size(&self) -> usize {
        self.inner.get_vocab_size(true)
    }

    /// Whether the loaded tokenizer had `<SEP>`, `<BOS>` and `<EOS>` itself (a model
    /// trained on the sample format) rather than having them added now.
    pub fn knows_sample_format(&self) -> bool {
        self.native
    }

    /// Id of `<SEP>`.
    pub fn sep_id(&self) -> u32 {
        self.sep
    }
    /// Id of `<BOS>`.
    pub fn bos_id(&self) -> u32 {
        self.bos
    }
    /// Id of `<EOS>`.
    pub fn eos_id(&self) -> u32 {
        self.eos
    }

    /// The wrapped `tokenizers` tokenizer.
    pub fn inner(&self) -> &Tokenizer {
        &self.inner
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trains_and_round_trips_with_specials() {
        let texts = [
            "put a washed apple on the table <BOS> 0.GotoLocation(countertop) 1.PickupObject(apple) <EOS>",
            "cool a mug <SEP> closer below left sink <BOS> 0.GotoLocation(fridge) <EOS>",
        ];
        let tok =
            PlanTokenizer::train(texts.iter().cycle().take(50), 400, &["fnk".into()]).unwrap();
        assert_eq!((tok.sep_id(), tok.bos_id(), tok.eos_id()), (0, 1, 2));
        let ids = tok.encode(texts[1]).unwrap();
        assert!(ids.contains(&tok.sep_id()) && ids.contains(&tok.bos_id()));
        assert_eq!(
            tok.decode(&ids, false).unwrap().replace(' ', ""),
            texts[1].replace(' ', "")
        );
        // The specials absorb surrounding spaces: parts encode like the whole.
        let goal = tok.encode("cool a mug").unwrap();
        assert_eq!(&ids[..goal.len()], goal.as_slice());
        assert_eq!(ids[goal.len()], tok.sep_id());
        let plan = tok.encode("0.GotoLocation(fridge) <EOS>").unwrap();
        assert_eq!(&ids[ids.len() - plan.len()..], plan.as_slice());
        assert_eq!(tok.encode("fnk").unwrap(), vec![3]);
    }
}
