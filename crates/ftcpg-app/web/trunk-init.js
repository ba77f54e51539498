// Trunk's initializer. Trunk calls onSuccess with the raw wasm exports and only then publishes
// the JS bindings as window.wasmBindings, announced by "TrunkApplicationStarted": start the
// playground there, as index.html does for `cargo xtask serve`.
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
          const handle = await window.wasmBindings.start("ftcpg-canvas");
          // The test hook, as in index.html.
          window.ftcpg = handle;
          status()?.remove();
          document.getElementById("ftcpg-canvas").focus();
        } catch (e) {
          fail(e);
        }
      }, { once: true });
    },
    onFailure: fail,
  };
}
