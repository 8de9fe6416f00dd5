//! Writes chosen frames of a GIF animation, composited as a viewer shows
//! them, to PNG files, for looking at frames one by one.
//!
//! `cargo run --release -p trustcov-viz --example gif_frames ANIMATION.gif OUT_PREFIX [K ...]`
//! writes `OUT_PREFIX-K.png` for each 0-based frame K (default: first,
//! middle and last).

use std::io::Cursor;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        eprintln!("usage: gif_frames ANIMATION.gif OUT_PREFIX [K ...]");
        std::process::exit(2);
    }
    let bytes = std::fs::read(&args[0]).expect("read the GIF");
    let frames = composited_frames(&bytes);
    let n = frames.len();
    let wanted: Vec<usize> = if args.len() > 2 {
        args[2..]
            .iter()
            .map(|k| k.parse().expect("frame numbers"))
            .collect()
    } else {
        vec![0, n / 2, n - 1]
    };
    for k in wanted {
        let (w, h, rgb) = &frames[k.min(n - 1)];
        let path = format!("{}-{k}.png", args[1]);
        let file = std::fs::File::create(&path).expect("create the PNG");
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), *w, *h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().expect("PNG header");
        writer.write_image_data(rgb).expect("PNG data");
        println!("{path} (frame {k} of {n})");
    }
}

/// Every frame of the GIF as (width, height, RGB) after compositing.
fn composited_frames(bytes: &[u8]) -> Vec<(u32, u32, Vec<u8>)> {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(Cursor::new(bytes)).expect("a GIF");
    let (w, h) = (dec.width() as usize, dec.height() as usize);
    let mut canvas = vec![255u8; w * h * 3];
    let mut out = Vec::new();
    while let Some(f) = dec.read_next_frame().expect("a frame") {
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let s = (y * f.width as usize + x) * 4;
                if f.buffer[s + 3] > 0 {
                    let d = ((y + f.top as usize) * w + x + f.left as usize) * 3;
                    canvas[d..d + 3].copy_from_slice(&f.buffer[s..s + 3]);
                }
            }
        }
        out.push((w as u32, h as u32, canvas.clone()));
    }
    out
}
