//! Reader for CTranslate2 `model.bin` files (format version 6, `WhisperSpec`), whole or split
//! into parts that join in order.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::SpeechError;

/// Element type of a CTranslate2 variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Ct2Dtype {
    F32,
    I8,
    I16,
    I32,
    F16,
    Bf16,
}

impl Ct2Dtype {
    fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0 => Self::F32,
            1 => Self::I8,
            2 => Self::I16,
            3 => Self::I32,
            4 => Self::F16,
            5 => Self::Bf16,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 => 1,
            Self::I16 | Self::F16 | Self::Bf16 => 2,
            Self::F32 | Self::I32 => 4,
        }
    }
}

/// One named array of a CTranslate2 model.
#[derive(Debug, Clone)]
pub(crate) struct Ct2Variable {
    pub dims: Vec<usize>,
    pub dtype: Ct2Dtype,
    data: std::ops::Range<usize>,
}

/// A parsed `model.bin`: the variables by name, their bytes kept in one buffer.
#[derive(Debug)]
pub(crate) struct Ct2Model {
    path: PathBuf,
    bytes: Vec<u8>,
    variables: HashMap<String, Ct2Variable>,
}

struct Cursor<'a> {
    bytes: &'a [u8],
    position: usize,
    path: &'a Path,
}

impl Cursor<'_> {
    fn take(&mut self, count: usize, what: &str) -> Result<std::ops::Range<usize>, SpeechError> {
        let end = self.position.checked_add(count).filter(|&end| end <= self.bytes.len());
        let Some(end) = end else {
            return Err(invalid(self.path, format!("file ends at byte {} while reading {what}", self.bytes.len())));
        };
        let range = self.position..end;
        self.position = end;
        Ok(range)
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], SpeechError> {
        let range = self.take(N, what)?;
        Ok(self.bytes[range].try_into().expect("range has N bytes"))
    }

    fn u8(&mut self, what: &str) -> Result<u8, SpeechError> {
        Ok(self.array::<1>(what)?[0])
    }

    fn u16(&mut self, what: &str) -> Result<u16, SpeechError> {
        Ok(u16::from_le_bytes(self.array(what)?))
    }

    fn u32(&mut self, what: &str) -> Result<u32, SpeechError> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }

    fn i32(&mut self, what: &str) -> Result<i32, SpeechError> {
        Ok(i32::from_le_bytes(self.array(what)?))
    }

    /// A uint16-length-prefixed, NUL-terminated string.
    fn string(&mut self, what: &str) -> Result<String, SpeechError> {
        let length = usize::from(self.u16(what)?);
        let range = self.take(length, what)?;
        let raw = &self.bytes[range];
        let raw = raw.strip_suffix(&[0]).unwrap_or(raw);
        String::from_utf8(raw.to_vec()).map_err(|_| invalid(self.path, format!("{what} is not UTF-8")))
    }
}

/// The files of a CTranslate2 whisper model: its weights (one `model.bin`, or the parts it was
/// split into, joined in order) and its `vocabulary.txt`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Ct2Files {
    /// `model.bin`, or its parts in the order their bytes join.
    pub weights: Vec<PathBuf>,
    /// The vocabulary, one byte-level BPE token a line, special tokens after the ordinary ones.
    pub vocabulary: PathBuf,
}

impl Ct2Files {
    /// The files of the model in `dir`: `model.bin`, else `model.bin.part1`, `model.bin.part2`, …
    /// (as many as follow each other), with `vocabulary.txt`.
    pub fn in_dir(dir: &Path) -> Result<Self, SpeechError> {
        let vocabulary = dir.join("vocabulary.txt");
        let whole = dir.join("model.bin");
        if whole.exists() {
            return Ok(Self { weights: vec![whole], vocabulary });
        }
        let parts: Vec<PathBuf> =
            (1..).map(|number| dir.join(format!("model.bin.part{number}"))).take_while(|part| part.exists()).collect();
        if parts.len() < 2 {
            return Err(invalid(dir, "neither model.bin nor model.bin.part1 + model.bin.part2 is there".into()));
        }
        Ok(Self { weights: parts, vocabulary })
    }
}

fn invalid(path: &Path, detail: String) -> SpeechError {
    SpeechError::InvalidCt2 { path: path.to_path_buf(), detail }
}

impl Ct2Model {
    /// Reads and indexes `path`.
    pub fn read(path: &Path) -> Result<Self, SpeechError> {
        let bytes = std::fs::read(path).map_err(|source| SpeechError::io(path, source))?;
        Self::from_bytes(path, bytes)
    }

    /// Reads the parts of one `model.bin`, joined in order (a single part is the whole file).
    pub fn read_joined(parts: &[PathBuf]) -> Result<Self, SpeechError> {
        let Some(first) = parts.first() else {
            return Err(invalid(Path::new("model.bin"), "no weight files given".into()));
        };
        if parts.len() == 1 {
            return Self::read(first);
        }
        let mut bytes = Vec::new();
        for part in parts {
            let mut file = std::fs::File::open(part).map_err(|source| SpeechError::io(part, source))?;
            std::io::Read::read_to_end(&mut file, &mut bytes).map_err(|source| SpeechError::io(part, source))?;
        }
        // Errors name the whole file the parts make up.
        let joined = first.with_extension("");
        Self::from_bytes(&joined, bytes)
    }

    /// Indexes the contents `bytes` of a `model.bin`; `path` names it in errors.
    pub fn from_bytes(path: &Path, bytes: Vec<u8>) -> Result<Self, SpeechError> {
        let mut cursor = Cursor { bytes: &bytes, position: 0, path };
        let version = cursor.i32("format version")?;
        if version != 6 {
            return Err(invalid(path, format!("format version {version}, expected 6")));
        }
        let spec = cursor.string("spec name")?;
        if spec != "WhisperSpec" {
            return Err(invalid(path, format!("spec {spec:?}, expected \"WhisperSpec\"")));
        }
        let _revision = cursor.i32("spec revision")?;
        let count = cursor.i32("variable count")?;
        let count = usize::try_from(count).map_err(|_| invalid(path, format!("negative variable count {count}")))?;
        let mut variables = HashMap::with_capacity(count);
        for _ in 0..count {
            let name = cursor.string("variable name")?;
            let ndims = usize::from(cursor.u8(&name)?);
            let mut dims = Vec::with_capacity(ndims);
            for _ in 0..ndims {
                dims.push(cursor.u32(&name)? as usize);
            }
            let code = cursor.u8(&name)?;
            let dtype = Ct2Dtype::from_code(code)
                .ok_or_else(|| invalid(path, format!("{name} has unknown dtype code {code}")))?;
            let byte_count = cursor.u32(&name)? as usize;
            let elements: usize = dims.iter().product();
            if elements * dtype.size() != byte_count {
                return Err(invalid(path, format!("{name} has {byte_count} bytes for shape {dims:?} of {dtype:?}")));
            }
            let data = cursor.take(byte_count, &name)?;
            variables.insert(name, Ct2Variable { dims, dtype, data });
        }
        let aliases = cursor.i32("alias count")?.max(0);
        for _ in 0..aliases {
            let alias = cursor.string("alias name")?;
            let target = cursor.string("alias target")?;
            if let Some(variable) = variables.get(&target).cloned() {
                variables.insert(alias, variable);
            }
        }
        Ok(Self { path: path.to_path_buf(), bytes, variables })
    }

    /// The variable `name`, or an error naming it.
    pub fn variable(&self, name: &str) -> Result<&Ct2Variable, SpeechError> {
        self.variables.get(name).ok_or_else(|| invalid(&self.path, format!("variable {name} is missing")))
    }

    /// Whether a variable called `name` exists.
    pub fn has(&self, name: &str) -> bool {
        self.variables.contains_key(name)
    }

    /// The raw little-endian bytes of `variable`.
    pub fn bytes(&self, variable: &Ct2Variable) -> &[u8] {
        &self.bytes[variable.data.clone()]
    }

    /// An integer scalar setting such as `encoder/num_heads`.
    pub fn scalar(&self, name: &str) -> Result<i64, SpeechError> {
        let variable = self.variable(name)?;
        let bytes = self.bytes(variable);
        let value = match (variable.dtype, bytes.len()) {
            (Ct2Dtype::I8, 1) => i64::from(bytes[0] as i8),
            (Ct2Dtype::I16, 2) => i64::from(i16::from_le_bytes([bytes[0], bytes[1]])),
            (Ct2Dtype::I32, 4) => i64::from(i32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])),
            _ => {
                return Err(invalid(
                    &self.path,
                    format!("{name} is not an integer scalar ({:?}, {:?})", variable.dtype, variable.dims),
                ));
            }
        };
        Ok(value)
    }

    /// The path the model was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
