//! Converts a CTranslate2 whisper directory into a GGML file:
//! `cargo run -p speech --example convert -- CT2_DIR OUT.ggml`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let [input, output] = arguments.as_slice() else {
        return Err("usage: convert CT2_DIR OUT.ggml".into());
    };
    let header = speech::convert_ct2_to_ggml(input.as_ref(), output.as_ref())?;
    println!("{header:?}");
    Ok(())
}
