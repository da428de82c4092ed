//! Reports: SVG charts, the files of a reduced shot and of a campaign, written atomically
//! (rendered in memory, then a temporary file or staging folder renamed into place).

pub mod campaign;
pub mod design_charts;
pub mod line_chart;
pub mod output;
pub mod shot;

/// Write `text` to `path` atomically.
pub fn write_atomic(path: &std::path::Path, text: &str) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    let tmp = tempfile::Builder::new()
        .prefix(".blastlab-partial-")
        .tempfile_in(dir)?;
    std::fs::write(tmp.path(), text)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
