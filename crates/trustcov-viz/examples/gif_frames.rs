//! Writes chosen frames of a GIF animation, composited as a viewer shows
//! them, to PNG files, for looking at frames one by one.
//!
//! `cargo run --release -p trustcov-viz --example gif_frames ANIMATION.gif OUT_PREFIX [K ...]`
//! writes `OUT_PREFIX-K.png` for each 0-based frame K (default: first,
//! middle and last).

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        eprintln!("usage: gif_frames ANIMATION.gif OUT_PREFIX [K ...]");
        std::process::exit(2);
    }
    let bytes = std::fs::read(&args[0]).expect("read the GIF");
    let gif = trustcov_viz::testing::composite_gif(&bytes, 255).expect("a GIF");
    let frames = gif.frames;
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
        let rgb = &frames[k.min(n - 1)];
        let (w, h) = (gif.width as u32, gif.height as u32);
        let path = format!("{}-{k}.png", args[1]);
        let file = std::fs::File::create(&path).expect("create the PNG");
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().expect("PNG header");
        writer.write_image_data(rgb).expect("PNG data");
        println!("{path} (frame {k} of {n})");
    }
}
