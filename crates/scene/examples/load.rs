//! Loads a scene file and prints a summary, its warnings, or its error:
//! `cargo run -p scene --example load -- scene.xml [name=value ...]`.

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        eprintln!("usage: load SCENE.xml [name=value ...]");
        std::process::exit(2);
    };
    let defines = args
        .filter_map(|a| {
            a.split_once('=')
                .map(|(k, v)| (k.to_string(), v.to_string()))
        })
        .collect();
    let options = scene::LoadOptions { defines };
    match scene::load_file(std::path::Path::new(&path), &options) {
        Ok(d) => {
            for w in &d.warnings {
                eprintln!("{w}");
            }
            let emitters = d
                .shapes
                .iter()
                .filter(|s| s.area_radiance.is_some())
                .count();
            println!(
                "{} shapes ({emitters} emitting), {} bsdfs, {}x{} film, {} spp, integrator {} (max_depth {})",
                d.shapes.len(),
                d.bsdfs.len(),
                d.film.width,
                d.film.height,
                d.spp,
                d.integrator.kind,
                d.integrator.max_depth
            );
        }
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
