#[derive(clap::Args)]
pub struct AnimateArgs {}

pub fn run(_args: AnimateArgs) -> anyhow::Result<()> {
    anyhow::bail!("not built yet")
}
