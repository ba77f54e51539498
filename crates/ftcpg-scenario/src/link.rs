//! A scenario as a link: its JSON, deflated and base64url-encoded into the URL's fragment
//! (`…/#scenario=…`), so that the server never sees it and any static copy of the page
//! replays it.

use std::io::{Read, Write};

use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use flate2::Compression;
use flate2::read::DeflateDecoder;
use flate2::write::DeflateEncoder;

use crate::ScenarioError;
use crate::format::Scenario;

/// The fragment key a link carries its scenario under.
pub const LINK_KEY: &str = "scenario=";
/// The most bytes a link's scenario may inflate to (a scenario of [`crate::MAX_EVENTS`]
/// events is about 5 MB), so that a crafted link cannot exhaust a page's memory.
const MAX_JSON_BYTES: u64 = 8 << 20;

/// The fragment's value for `scenario` (what follows `#scenario=`).
pub fn encode(scenario: &Scenario) -> String {
    let mut deflate = DeflateEncoder::new(Vec::new(), Compression::best());
    deflate
        .write_all(scenario.to_json().as_bytes())
        .expect("writing to memory");
    URL_SAFE_NO_PAD.encode(deflate.finish().expect("writing to memory"))
}

/// `base` (the page's address, any fragment dropped) with the scenario in its fragment.
pub fn link(base: &str, scenario: &Scenario) -> String {
    let base = base.split('#').next().unwrap_or(base);
    format!("{base}#{LINK_KEY}{}", encode(scenario))
}

/// Reads a whole link, a fragment (`#scenario=…`) or the bare encoded value.
pub fn decode(link: &str) -> Result<Scenario, ScenarioError> {
    let link = link.trim();
    let value = match link.rsplit_once(LINK_KEY) {
        Some((_, value)) => value,
        None if link.contains('#') => return Err(ScenarioError::NoScenario),
        None => link,
    };
    // A value cut short inside a word, or padded by a mail client, still names the problem.
    let value = value
        .split('&')
        .next()
        .unwrap_or(value)
        .trim_end_matches('=');
    let deflated = URL_SAFE_NO_PAD
        .decode(value)
        .map_err(|e| ScenarioError::Link(format!("cut short or corrupt: not base64url ({e})")))?;
    let mut json = String::new();
    DeflateDecoder::new(deflated.as_slice())
        .take(MAX_JSON_BYTES)
        .read_to_string(&mut json)
        .map_err(|e| ScenarioError::Link(format!("cut short or corrupt ({e})")))?;
    Scenario::from_json(&json)
}
