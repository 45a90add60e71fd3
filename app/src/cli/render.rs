//! `poise render`: the real workbench drawn offscreen (wgpu, no window) into a PNG.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};

use crate::action::PanelKind;

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// A project file (default: the embedded default project).
    project: Option<PathBuf>,
    /// The PNG file to write.
    #[arg(long)]
    out: PathBuf,
    /// Image size in pixels, WIDTHxHEIGHT (64 to 8192 each).
    #[arg(long, default_value = "1280x800", value_parser = crate::render::parse_size)]
    size: [f32; 2],
    /// What to draw.
    #[arg(long, value_enum, default_value = "all")]
    panel: PanelKind,
}

impl RenderArgs {
    pub fn run(&self) -> Result<i32> {
        // Mesa's device-select Vulkan layer tries a Wayland connection and prints
        // `XDG_RUNTIME_DIR is invalid` on a headless machine, although the render succeeds.
        // Without a runtime directory the render runs in a child with that layer off (the
        // variable Mesa documents for it).
        let runtime_ok = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir());
        if !runtime_ok
            && std::env::var_os("NODEVICE_SELECT").is_none()
            && let Ok(exe) = std::env::current_exe()
        {
            let mut cmd = std::process::Command::new(exe);
            cmd.arg("render");
            if let Some(p) = &self.project {
                cmd.arg(p);
            }
            let panel = self.panel.to_possible_value().map_or("all".to_string(), |v| v.get_name().to_string());
            cmd.arg("--out")
                .arg(&self.out)
                .arg("--size")
                .arg(format!("{}x{}", self.size[0], self.size[1]))
                .arg("--panel")
                .arg(panel)
                .env("NODEVICE_SELECT", "1");
            if let Ok(status) = cmd.status() {
                return Ok(status.code().unwrap_or(1));
            }
        }
        crate::render::render_png(self.project.as_deref(), &self.out, self.size, self.panel)?;
        say!("wrote {}", self.out.display());
        Ok(0)
    }
}
