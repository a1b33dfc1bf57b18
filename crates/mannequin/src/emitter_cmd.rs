#[derive(clap::Subcommand)]
pub enum EmitterCommand {}

pub fn run(command: EmitterCommand) -> anyhow::Result<()> {
    match command {}
}
