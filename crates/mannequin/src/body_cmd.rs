#[derive(clap::Subcommand)]
pub enum BodyCommand {}

pub fn run(command: BodyCommand) -> anyhow::Result<()> {
    match command {}
}
