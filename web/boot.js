// The playground's initialiser, in Trunk's initializer shape: Trunk calls onStart, loads the
// wasm, publishes the JS bindings as window.wasmBindings and announces
// "TrunkApplicationStarted"; `cargo xtask build-web`'s loader does the same steps. The page
// starts there and installs the test hook `window.ftcpg` (its methods: crates/ftcpg-app/src/web.rs;
// the canvas id differs from the hook's name because ids become window properties).
export default function initializer() {
  const status = () => document.getElementById("status");
  const fail = (e) => {
    const s = status();
    if (s) {
      s.textContent = "The playground could not start: " + e +
        ". It needs WebGL2 or WebGPU (any current Chrome, Firefox or Safari).";
      s.className = "error";
    }
    window.ftcpg = { error: String(e) };
  };
  return {
    onStart: () => {
      addEventListener("TrunkApplicationStarted", async () => {
        try {
          window.ftcpg = await window.wasmBindings.start("ftcpg-canvas");
          status()?.remove();
          document.getElementById("ftcpg-canvas").focus();
          // A shared link pasted into this tab changes only the fragment: replay it too.
          addEventListener("hashchange", () => {
            if (location.hash.includes("scenario=")) window.ftcpg.openLink(location.href);
          });
        } catch (e) {
          fail(e);
        }
      }, { once: true });
    },
    onFailure: fail,
  };
}
