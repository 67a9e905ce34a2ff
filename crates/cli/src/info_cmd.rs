//! `manylight info SCENE`: a summary of what was loaded.

use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct InfoArgs {
    /// Scene file (Mitsuba XML).
    scene: PathBuf,
    /// Define or override a scene parameter (`<default name=...>`), e.g. -D spp=64.
    #[arg(short = 'D', value_parser = crate::parse_define)]
    define: Vec<(String, String)>,
}

pub fn run(args: InfoArgs) -> Result<()> {
    let options = scene::LoadOptions {
        defines: args.define,
    };
    let desc = scene::load_file(&args.scene, &options)?;
    print!("{}", manylight::info::describe(&args.scene, &desc));
    Ok(())
}
