#[derive(clap::Args)]
pub struct ViewArgs {}

pub fn run(_args: ViewArgs) -> anyhow::Result<()> {
    anyhow::bail!("not built yet")
}
