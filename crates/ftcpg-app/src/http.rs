//! HTTP for the server client: `fetch` in the browser (through ehttp), relative to the page's
//! origin. Natively there is no page, so every request answers that there is no server.

/// A finished request: the body of a 2xx answer, or a message (the server's `error` text).
pub type Answer = Result<Vec<u8>, String>;

#[cfg(target_arch = "wasm32")]
fn answer(result: ehttp::Result<ehttp::Response>) -> Answer {
    let response = result?;
    if response.ok {
        return Ok(response.bytes);
    }
    let message = serde_json::from_slice::<ftcpg_schema::ErrorBody>(&response.bytes)
        .map(|b| b.error)
        .unwrap_or_else(|_| response.status_text.clone());
    Err(format!("{} {message}", response.status))
}

#[cfg(target_arch = "wasm32")]
pub fn get(url: &str, done: impl FnOnce(Answer) + Send + 'static) {
    ehttp::fetch(ehttp::Request::get(url), move |r| done(answer(r)));
}

#[cfg(target_arch = "wasm32")]
pub fn post_json(url: &str, body: &str, token: &str, done: impl FnOnce(Answer) + Send + 'static) {
    let request = ehttp::Request::post(url, body.as_bytes().to_vec())
        .with_header("Content-Type", "application/json")
        .with_header("Authorization", format!("Bearer {}", token.trim()));
    ehttp::fetch(request, move |r| done(answer(r)));
}

/// Streams a response body chunk by chunk; an empty chunk ends it.
#[cfg(target_arch = "wasm32")]
pub fn stream(url: &str, on_chunk: impl Fn(Answer) + Send + 'static) {
    use ehttp::streaming::Part;
    use std::ops::ControlFlow;
    ehttp::streaming::fetch(ehttp::Request::get(url), move |part| match part {
        Ok(Part::Response(r)) if r.ok => ControlFlow::Continue(()),
        Ok(Part::Response(r)) => {
            on_chunk(Err(format!("{} {}", r.status, r.status_text)));
            ControlFlow::Break(())
        }
        Ok(Part::Chunk(bytes)) if bytes.is_empty() => ControlFlow::Break(()),
        Ok(Part::Chunk(bytes)) => {
            on_chunk(Ok(bytes));
            ControlFlow::Continue(())
        }
        Err(e) => {
            on_chunk(Err(e));
            ControlFlow::Break(())
        }
    });
}

#[cfg(not(target_arch = "wasm32"))]
const NATIVE: &str = "the server panel works in the browser page that `cargo xtask serve` serves";

#[cfg(not(target_arch = "wasm32"))]
pub fn get(_url: &str, done: impl FnOnce(Answer) + Send + 'static) {
    done(Err(NATIVE.into()));
}

#[cfg(not(target_arch = "wasm32"))]
pub fn post_json(
    _url: &str,
    _body: &str,
    _token: &str,
    done: impl FnOnce(Answer) + Send + 'static,
) {
    done(Err(NATIVE.into()));
}

#[cfg(not(target_arch = "wasm32"))]
pub fn stream(_url: &str, on_chunk: impl Fn(Answer) + Send + 'static) {
    on_chunk(Err(NATIVE.into()));
}
