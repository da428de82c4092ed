//! The parts every report page is made of: the HTML skeleton with its style sheet, a
//! figure with its caption, the warnings box, the shot pages' file names and the numbers'
//! cells. The shot, campaign and bar pages ([`super::html`], [`super::bar_page`]) build on
//! these and on nothing of each other's.

use super::figure::esc;
use std::fmt::Write as _;

const CSS: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;margin:24px auto;max-width:900px;color:#222;line-height:1.4}\
h1{font-size:22px;margin-bottom:4px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;font-size:13px;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 7px;text-align:right}\
th{background:#f1f1f1}td.l,th.l{text-align:left}.warn{background:#fff4e0;border:2px solid #d55e00;padding:8px 14px;margin:12px 0}\
.ok{background:#eef7f1;border:1px solid #009e73;padding:6px 14px}figure{margin:14px 0}figcaption{font-size:13px;color:#555}\
.small{font-size:12px;color:#555}code{font-size:12px}";

/// What the files of a report are called: the shot pages beside the campaign's index.
pub fn shot_file(id: &str) -> String {
    format!("{id}.html")
}

pub(super) fn mpa(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:.3}", x / 1e6))
}
pub(super) fn ms(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:.3}", x * 1e3))
}
pub(super) fn pct(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:+.1}%", 100.0 * x))
}

pub(super) fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        esc(title)
    )
}

pub(super) fn figure(svg: &str, caption: &str) -> String {
    format!(
        "<figure>\n{svg}<figcaption>{}</figcaption>\n</figure>\n",
        esc(caption)
    )
}

pub(super) fn warnings(w: &[String]) -> String {
    if w.is_empty() {
        return "<div class=\"ok\">No warnings.</div>\n".into();
    }
    let mut s = String::from("<div class=\"warn\"><b>Warnings</b><ul>\n");
    for x in w {
        let _ = writeln!(s, "<li>{}</li>", esc(x));
    }
    s + "</ul></div>\n"
}
