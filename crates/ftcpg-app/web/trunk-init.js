// Trunk's initializer: after the module loads, start the playground and expose window.ftcpg.
export default function initializer() {
  return {
    onSuccess: async (wasm) => {
      const handle = await wasm.start("ftcpg-canvas");
      window.ftcpg = {
        state: () => JSON.parse(handle.state()),
        setJointHealth: (joint, state) => handle.setJointHealth(joint, state),
        loadServerModel: (name) => handle.loadServerModel(name),
        startJob: (token, preset, iterations) => handle.startJob(token, preset, iterations),
        loadJobModel: () => handle.loadJobModel(),
        setController: (name) => handle.setController(name),
        measureTicks: (ticks) => handle.measureTicks(ticks),
      };
    },
  };
}
