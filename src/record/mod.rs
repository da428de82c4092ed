//! Shot records: the model, its three on-disk layouts (CSV, HDF5, MCAP) and the import of
//! other programs' text exports. See `RECORDS.md` in the design folder.
//!
//! [`read_record`] recognises the layout from the file's content (HDF5 and MCAP by their
//! signatures, blastlab CSV by its `#` metadata and comma header, anything else textual as a
//! foreign export), never from the name alone. [`write_record`] picks the layout from the
//! extension and writes atomically: to a temporary file beside the target, renamed into place
//! only once complete, so a failure leaves no partial output.

pub mod csv;
pub mod csv_body;
pub mod edit;
pub mod error;
pub mod foreign;
pub mod hdf5;
pub mod import;
pub mod join;
pub mod mat;
pub mod mcap;
pub mod mcap_write;
pub mod model;
pub mod sheet;
pub mod stats;
pub mod synthetic;
pub mod tdms;
pub mod text;
pub mod timebase;

pub use error::{RecordError, Result, WriteCause};
pub use foreign::{safe_name, ImportHints, ImportReport};
pub use model::{
    specimen_keys, Channel, ChannelKind, ChannelStats, Meta, MetaValue, Record, ShotKind,
    SpecimenMeta,
};

use std::io::Read;
use std::path::Path;

/// The on-disk layouts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    Csv,
    Hdf5,
    Mcap,
    Foreign,
    /// NI TDMS (read only).
    Tdms,
    /// MATLAB level-5 `.mat` (read only).
    Mat,
    /// A spreadsheet workbook: `.xlsx`, `.ods`, `.xls` (read only).
    Sheet,
}

impl Layout {
    pub fn as_str(self) -> &'static str {
        match self {
            Layout::Csv => "csv",
            Layout::Hdf5 => "hdf5",
            Layout::Mcap => "mcap",
            Layout::Foreign => "foreign",
            Layout::Tdms => "tdms",
            Layout::Mat => "mat",
            Layout::Sheet => "sheet",
        }
    }

    /// The layout to write, from the output's extension.
    pub fn for_output(path: &Path) -> Result<Layout> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "csv" => Ok(Layout::Csv),
            "h5" | "hdf5" | "he5" => Ok(Layout::Hdf5),
            "mcap" => Ok(Layout::Mcap),
            _ => Err(RecordError::UnknownExtension {
                path: path.to_path_buf(),
                ext,
            }),
        }
    }
}

/// A record as read, with the layout it was in and, for foreign exports, what the importer
/// detected.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub record: Record,
    pub layout: Layout,
    pub import: Option<ImportReport>,
}

/// The first 64 KiB of `path` (all of it when shorter): what layouts are recognised from.
fn head_of(path: &Path) -> Result<Vec<u8>> {
    // a record is a regular file (a link to one is followed): a FIFO given as a record
    // blocked every command forever, a device never ends (issue 31)
    crate::io::check_regular(path, true).map_err(|e| RecordError::Read {
        path: path.to_path_buf(),
        source: match e.kind() {
            std::io::ErrorKind::InvalidInput => {
                std::io::Error::new(e.kind(), format!("{e}; a record file was expected"))
            }
            _ => e,
        },
    })?;
    let mut f = std::fs::File::open(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut head = vec![0u8; 1 << 16];
    let mut got = 0;
    while got < head.len() {
        let n = f
            .read(&mut head[got..])
            .map_err(|source| RecordError::Read {
                path: path.to_path_buf(),
                source,
            })?;
        if n == 0 {
            break;
        }
        got += n;
    }
    head.truncate(got);
    Ok(head)
}

/// Recognise the layout of `path` from its first bytes.
pub fn detect_layout(path: &Path) -> Result<Layout> {
    let head = head_of(path)?;
    if head.starts_with(hdf5::SIGNATURE) {
        return Ok(Layout::Hdf5);
    }
    if head.starts_with(mcap::MAGIC) {
        return Ok(Layout::Mcap);
    }
    if head.starts_with(tdms::MAGIC) {
        return Ok(Layout::Tdms);
    }
    // a MATLAB -v7.3 file is HDF5 behind a 512-byte header: the MAT reader says what to do
    if head.starts_with(mat::MAGIC) || head.starts_with(mat::MAGIC_73) {
        return Ok(Layout::Mat);
    }
    if sheet::sniff(&head) {
        return Ok(Layout::Sheet);
    }
    // an HDF5 user block puts the signature at 512, 1024, 2048, ...
    let mut off = 512;
    while off + 8 <= head.len() {
        if &head[off..off + 8] == hdf5::SIGNATURE {
            return Ok(Layout::Hdf5);
        }
        off *= 2;
    }
    if head.is_empty() {
        return Err(RecordError::UnknownLayout {
            path: path.to_path_buf(),
            found: "an empty file".into(),
        });
    }
    let near = |sig: &[u8]| {
        head.len() >= sig.len() && head.iter().zip(sig).filter(|(a, b)| a != b).count() <= 2
    };
    if near(hdf5::SIGNATURE) || near(mcap::MAGIC) {
        return Err(RecordError::UnknownLayout {
            path: path.to_path_buf(),
            found: "a damaged HDF5 or MCAP signature".into(),
        });
    }
    // a JSON file beside the records (a twin's truth, a reduction) is not a record: say so
    // before a text reader reads its braces as a delimiter
    let text_start = head
        .iter()
        .position(|b| !b.is_ascii_whitespace() && *b != 0xEF && *b != 0xBB && *b != 0xBF);
    if let Some(k) = text_start {
        let next = head[k + 1..].iter().find(|b| !b.is_ascii_whitespace());
        if matches!(head[k], b'{' | b'[') && matches!(next, None | Some(b'"' | b'{' | b'}' | b']'))
        {
            return Err(RecordError::UnknownLayout {
                path: path.to_path_buf(),
                found: "it is a JSON file (a truth or results file beside the records?)".into(),
            });
        }
    }
    if csv::sniff(&head) {
        return Ok(Layout::Csv);
    }
    if foreign::sniff(&head) {
        return Ok(Layout::Foreign);
    }
    Err(RecordError::UnknownLayout {
        path: path.to_path_buf(),
        found: format!("binary data starting {:02x?}", &head[..head.len().min(8)]),
    })
}

/// Read and check a record in any layout.
///
/// ```
/// use blastlab::record::{read_record, write_record};
/// // a direct shot of the bundled campaign (CSV), written as MCAP and read back bit for bit
/// let rec = read_record("fixtures/twin/D01.csv".as_ref())?.record;
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("D01.mcap");
/// write_record(&rec, &path)?;
/// let back = read_record(&path)?.record;
/// assert_eq!(back.shot_id(), "D01");
/// assert_eq!(back.channels.len(), 6);
/// assert_eq!(back.channels[0].samples, rec.channels[0].samples);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read_record(path: &Path) -> Result<Loaded> {
    read_record_with(path, &ImportHints::default())
}

/// The digest of the record file `path` started earlier
/// ([`crate::provenance::PendingSha256`]), a failure to read it as the record's error.
pub fn wait_digest(pending: crate::provenance::PendingSha256, path: &Path) -> Result<String> {
    pending.wait().map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Stamp the provenance of a record derived from the file `input` by `action`
/// ([`Record::stamp_provenance`]), with the input's SHA-256 from `hash` (started when the
/// input was opened, taken on another core while it was read).
pub fn stamp_derived(
    record: &mut Record,
    input: &Path,
    action: &str,
    hash: crate::provenance::PendingSha256,
) -> Result<()> {
    let sha = wait_digest(hash, input)?;
    record.stamp_provenance(action, &input.to_string_lossy(), &sha);
    Ok(())
}

/// As [`read_record`], with hints that take precedence over what a foreign export says.
pub fn read_record_with(path: &Path, hints: &ImportHints) -> Result<Loaded> {
    let layout = detect_layout(path)?;
    let (record, import) = match layout {
        Layout::Csv => (csv::read(path)?, None),
        Layout::Hdf5 => (hdf5::read(path)?, None),
        Layout::Mcap => (mcap::read(path)?, None),
        Layout::Tdms => {
            let (r, rep) = tdms::read(path)?;
            (r, Some(rep))
        }
        Layout::Mat => {
            let (r, rep) = mat::read(path, hints)?;
            (r, Some(rep))
        }
        Layout::Sheet => {
            let (r, rep) = sheet::read(path, hints)?;
            (r, Some(rep))
        }
        Layout::Foreign => {
            let (r, mut rep) = foreign::read(path, hints)?;
            // say why it is not a blastlab CSV, so a misread file is noticed
            if let Err(why) = csv::recognise(&head_of(path)?) {
                rep.notes.insert(
                    0,
                    format!("read as a foreign export, not the blastlab CSV layout: {why}"),
                );
            }
            (r, Some(rep))
        }
    };
    record.validate(path)?;
    Ok(Loaded {
        record,
        layout,
        import,
    })
}

/// Write `record` to `path` in the layout its extension names, atomically.
pub fn write_record(record: &Record, path: &Path) -> Result<()> {
    write_record_packed(record, path, Packing::Archive)
}

/// How tightly a written record is compressed (chosen by measurement, BENCHMARKS.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Packing {
    /// Raw and imported records, kept for years: HDF5 shuffle + deflate level 2 (within 2%
    /// of level 4's size, 4:1 on 16-bit DAQ samples), MCAP zstd level 3.
    Archive,
    /// Products made again from their raw record at will (`filter`, `reduce --out`):
    /// filtered signals in Pa compress only ~1.4:1, so HDF5 is written uncompressed (h5py's
    /// own default; half of `filter`'s time saved for 45% more bytes) and MCAP with zstd
    /// level 1.
    Derived,
}

/// [`write_record`] with the packing given.
pub fn write_record_packed(record: &Record, path: &Path, packing: Packing) -> Result<()> {
    let layout = Layout::for_output(path)?;
    record.validate(path)?;
    let werr = |source: WriteCause| RecordError::Write {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let tmp = tempfile::Builder::new()
        .prefix(".blastlab-partial-")
        .suffix(&ext)
        .tempfile_in(dir)
        .map_err(|e| {
            // the io error kept (its kind for a caller), with where it happened
            let what = format!("cannot create a temporary file in {}: {e}", dir.display());
            werr(std::io::Error::new(e.kind(), what).into())
        })?;
    match layout {
        Layout::Csv => {
            csv::write(record, tmp.as_file()).map_err(|e| werr(e.into()))?;
        }
        Layout::Mcap => {
            let w = std::io::BufWriter::with_capacity(1 << 20, tmp.as_file());
            mcap::write(record, w, path, packing)?;
        }
        Layout::Hdf5 => {
            hdf5::write(record, tmp.path(), packing).map_err(|e| match e {
                RecordError::Write { source, .. } => werr(source),
                other => other,
            })?;
        }
        Layout::Foreign | Layout::Tdms | Layout::Mat | Layout::Sheet => {
            return Err(RecordError::UnknownExtension {
                path: path.to_path_buf(),
                ext,
            })
        }
    }
    tmp.as_file().sync_all().map_err(|e| werr(e.into()))?;
    #[cfg(unix)]
    {
        // tempfile creates 0600; a record is an ordinary file for the lab to share
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))
            .map_err(|e| werr(e.into()))?;
    }
    tmp.persist(path).map_err(|e| werr(e.error.into()))?;
    Ok(())
}
