//! The encoder's reference and benchmark baseline: the same model through candle-transformers'
//! `BertModel`, tokenized and mean-pooled as `BertEncoder` does (shared by the text tests and
//! the text benchmark).

/// candle-transformers' `BertModel` on a model directory's weights, on one thread.
pub struct CandleBert {
    model: candle_transformers::models::bert::BertModel,
    tokenizer: tokenizers::Tokenizer,
    pool: rayon::ThreadPool,
}

impl CandleBert {
    /// Loads the model and its tokenizer (without the tokenizer file's fixed padding, cut at
    /// 256 tokens as the encoder cuts).
    pub fn load(dir: &std::path::Path) -> Self {
        let config = std::fs::read_to_string(dir.join("config.json")).expect("config.json");
        let config = serde_json::from_str(&config).expect("a BERT config");
        let weights = std::fs::read(dir.join("model.safetensors")).expect("model.safetensors");
        let device = candle_core::Device::Cpu;
        let vb = candle_nn::VarBuilder::from_buffered_safetensors(weights, candle_core::DType::F32, &device)
            .expect("safetensors");
        let model = candle_transformers::models::bert::BertModel::load(vb, &config).expect("BertModel loads");
        let mut tokenizer = tokenizers::Tokenizer::from_file(dir.join("tokenizer.json")).expect("tokenizer");
        tokenizer.with_padding(None);
        let truncation = tokenizers::TruncationParams { max_length: 256, ..Default::default() };
        tokenizer.with_truncation(Some(truncation)).expect("truncation at 256 tokens");
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a thread");
        Self { model, tokenizer, pool }
    }

    /// The mean-pooled, unit-length embedding of `text`.
    pub fn embed(&self, text: &str) -> Vec<f32> {
        let ids = self.tokenizer.encode(text, true).expect("tokenizes").get_ids().to_vec();
        let ids = candle_core::Tensor::new(ids.as_slice(), &candle_core::Device::Cpu).unwrap().unsqueeze(0).unwrap();
        let hidden = self
            .pool
            .install(|| self.model.forward(&ids, &ids.zeros_like()?, Some(&ids.ones_like()?)))
            .expect("BertModel runs");
        let mut pooled: Vec<f32> = hidden.mean(1).unwrap().flatten_all().unwrap().to_vec1().unwrap();
        let length = pooled.iter().map(|x| x * x).sum::<f32>().sqrt();
        pooled.iter_mut().for_each(|x| *x /= length);
        pooled
    }
}
