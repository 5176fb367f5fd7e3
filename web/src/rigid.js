// The rigid blend of the page: computed by the server (POST /api/positions, the library's
// RigidBlender, as `blend --method rigid`), which answers #V × 3 float32 positions. While the
// weights change (a drag, the animation playing) requests are coalesced: at most one is in flight,
// and when it returns only the latest weights asked for meanwhile are sent, so the shape always
// ends at the last weights.

//! onPositions(Float32Array 3V, { serverMs, roundTripMs }) shows an answer; onError(message) a
//! refusal (the server's one-line message).
export function createRigidClient({ onPositions, onError }) {
  let inFlight = false;
  let pending = null;     // the latest body not yet sent
  let generation = 0;     // cancel() makes answers to earlier requests stale
  let waiters = [];       // idle() promises
  const times = [];       // { serverMs, roundTripMs } of every answer shown

  const settle = () => {
    if (inFlight || pending) return;
    for (const resolve of waiters) resolve();
    waiters = [];
  };
  const send = async (body) => {
    inFlight = true;
    const mine = generation;
    const start = performance.now();
    try {
      const response = await fetch("api/positions", {
        method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
      });
      if (!response.ok) throw new Error((await response.text()).trim() || `HTTP ${response.status}`);
      const bytes = await response.arrayBuffer();
      const roundTripMs = performance.now() - start;
      const serverMs = Number(/dur=([0-9.]+)/.exec(response.headers.get("Server-Timing") ?? "")?.[1] ?? NaN);
      if (mine === generation) {
        times.push({ serverMs, roundTripMs });
        onPositions(new Float32Array(bytes), { serverMs, roundTripMs });
      }
    } catch (e) {
      if (mine === generation) onError(`rigid blend: ${e.message}`);
    } finally {
      inFlight = false;
      if (pending) {  // (cancel() clears it: what is pending now is current)
        const next = pending;
        pending = null;
        send(next);
      } else settle();
    }
  };

  return {
    //! Asks for the rigid blend of `body` (the /api/blend body: weights, mode, base, ...).
    request(body) {
      if (inFlight) pending = body;
      else send(body);
    },
    //! Drops what is pending and ignores the answer in flight (the page went back to linear).
    cancel() {
      ++generation;
      pending = null;
      if (!inFlight) settle();
    },
    //! Resolves when nothing is in flight or pending (the last answer shown).
    idle() {
      return new Promise((resolve) => { waiters.push(resolve); settle(); });
    },
    //! The times of the answers shown so far.
    times: () => times.slice(),
  };
}
