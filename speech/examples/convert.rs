//! Converts a CTranslate2 whisper directory into a GGML file:
//! `cargo run -p speech --example convert -- CT2_DIR OUT.ggml [f16|q8_0]` (f16 by default).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let (input, output, format) = match arguments.as_slice() {
        [input, output] => (input, output, speech::MatrixFormat::F16),
        [input, output, format] if format == "f16" => (input, output, speech::MatrixFormat::F16),
        [input, output, format] if format == "q8_0" => (input, output, speech::MatrixFormat::Q8_0),
        _ => return Err("usage: convert CT2_DIR OUT.ggml [f16|q8_0]".into()),
    };
    let header = speech::convert_ct2_to_ggml(input.as_ref(), output.as_ref(), format)?;
    println!("{header:?}");
    Ok(())
}
