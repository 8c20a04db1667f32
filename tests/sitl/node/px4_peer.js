// PX4's side of quadwind sitl px4, played by an independent MAVLink implementation (the npm
// package node-mavlink and its generated mavlink-mappings): every frame the bridge sends must
// parse with a valid checksum; one HIL_SENSOR a frame, time_usec by the frame, fields_updated
// as the rates say; at rest -g on z (FRD) and the home in 1e7 deg; the answers are
// HIL_ACTUATOR_CONTROLS serialized by node-mavlink from a hover controller of this file's own.
// Usage: node px4_peer.js PORT SECONDS; prints one JSON line of what it saw, exit 1 on a
// failed check.
'use strict'
const net = require('net')
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common, send } =
  require('node-mavlink')

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY }
const HOME = [47.397742, 8.545594, 488.0]
const G = 9.81
const port = Number(process.argv[2])
const seconds = Number(process.argv[3] || 30)
const fails = []
const check = (ok, what) => { if (!ok && fails.length < 20) fails.push(what) }

// the paper's plus quad, ArduPilot's quad plus-reversed order (right, left, front, back),
// u = omega / omega_max: a position PID to tilt and thrust, an attitude PD to moments
const V = { m: 1.45, d: 0.225, ct: 8.517e-6, cq: 2.026e-7, wmax: 914, J: [0.041, 0.041, 0.043] }
const integ = [0, 0, 0]
const clamp = (x, a, b) => Math.min(b, Math.max(a, x))
function hover (pos, vel, q, rate, dt) {
  const target = [0, 0, -6]
  const acc = [0, 1, 2].map(k => {
    const e = target[k] - pos[k]
    integ[k] = clamp(integ[k] + e * dt, -2, 2)
    return 2.0 * e + 0.8 * integ[k] - 2.8 * vel[k]
  })
  const [w, x, y, z] = q
  const roll = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
  const pitch = Math.asin(clamp(2 * (w * y - z * x), -1, 1))
  const yaw = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
  const fwd = Math.cos(yaw) * acc[0] + Math.sin(yaw) * acc[1]
  const right = -Math.sin(yaw) * acc[0] + Math.cos(yaw) * acc[1]
  const pc = clamp(Math.atan2(-fwd, G), -0.5, 0.5); const rc = clamp(Math.atan2(right, G), -0.5, 0.5)
  const thrust = V.m * (G - acc[2]) / Math.max(0.5, Math.cos(roll) * Math.cos(pitch))
  const err = [rc - roll, pc - pitch, Math.atan2(Math.sin(-yaw), Math.cos(-yaw))]
  const kp = [150, 150, 20]; const kd = [22, 22, 8]
  const mo = [0, 1, 2].map(k => V.J[k] * (kp[k] * err[k] - kd[k] * rate[k]))
  const t4 = thrust / 4; const yw = mo[2] / (4 * V.cq / V.ct)
  const t = [t4 - mo[0] / (2 * V.d) - yw, t4 + mo[0] / (2 * V.d) - yw,
    t4 + mo[1] / (2 * V.d) + yw, t4 - mo[1] / (2 * V.d) + yw]
  return t.map(f => clamp(Math.sqrt(Math.max(f, 0) / V.ct) / V.wmax, 0, 1))
}

// the bridge's documented local tangent plane (docs/sitl.md, "Units"), inverted
function ned (lat, lon, alt) {
  const a = 6378137.0; const e2 = 6.69437999014e-3; const phi = HOME[0] * Math.PI / 180
  const w = Math.sqrt(1 - e2 * Math.sin(phi) ** 2)
  return [(lat - HOME[0]) * Math.PI / 180 * (a * (1 - e2) / w ** 3 + HOME[2]),
    (lon - HOME[1]) * Math.PI / 180 * (a / w + HOME[2]) * Math.cos(phi), HOME[2] - alt]
}

const sock = net.connect({ host: '127.0.0.1', port })
sock.setNoDelay(true)
const splitter = new MavLinkPacketSplitter()
const reader = sock.pipe(splitter).pipe(new MavLinkPacketParser())
const proto = new MavLinkProtocolV2(1, 1)
const seen = { HEARTBEAT: 0, HIL_SENSOR: 0, HIL_GPS: 0, HIL_STATE_QUATERNION: 0, other: 0 }
let lastUs = -1; let frame = 0; let sensor = null

reader.on('data', packet => {
  const clazz = REGISTRY[packet.header.msgid]
  check(packet.header.magic === 0xFD, 'a frame not MAVLink 2')
  if (!clazz) { seen.other++; return }
  const msg = packet.protocol.data(packet.payload, clazz)
  seen[clazz.MSG_NAME] = (seen[clazz.MSG_NAME] || 0) + 1
  if (clazz === common.HilSensor) {
    const us = Number(msg.timeUsec)
    check(lastUs < 0 ? us === 0 : us === lastUs + 4000, `time_usec ${us} after ${lastUs}`)
    lastUs = us
    check((msg.fieldsUpdated & 0x3f) === 0x3f, `fields_updated 0x${msg.fieldsUpdated.toString(16)}`)
    check((msg.fieldsUpdated & 0x1a00) === 0 || (msg.fieldsUpdated & 0x1a00) === 0x1a00, 'baro in part')
    check((msg.fieldsUpdated & 0x1a00) !== 0 === (frame % 5 === 0), `baro at frame ${frame}`)
    if (frame === 0) {
      check(Math.abs(msg.zacc + G) < 1e-4 && Math.abs(msg.xacc) < 1e-4, `at rest zacc ${msg.zacc}`)
      check(Math.abs(msg.absPressure - 101325 * (1 - 0.0065 * 493 / 288.15) ** 5.255877 / 100) < 0.05,
        `abs_pressure ${msg.absPressure} hPa`)
    }
    sensor = msg
  } else if (clazz === common.HilGps) {
    check(msg.fixType === 3 && Math.abs(msg.lat - HOME[0] * 1e7) < 2e4, `HIL_GPS lat ${msg.lat}`)
  } else if (clazz === common.HilStateQuaternion) {
    check(sensor !== null, 'HIL_STATE_QUATERNION before HIL_SENSOR')
    if (frame === 0) {
      check(msg.lat === Math.round(HOME[0] * 1e7) && msg.lon === Math.round(HOME[1] * 1e7),
        `home ${msg.lat} ${msg.lon} (1e7 deg)`)
      check(msg.alt === 493000, `alt ${msg.alt} mm`)
    }
    const pos = ned(msg.lat * 1e-7, msg.lon * 1e-7, msg.alt * 1e-3)
    const vel = [msg.vx / 100, msg.vy / 100, msg.vz / 100]
    const u = hover(pos, vel, msg.attitudeQuaternion, [msg.rollspeed, msg.pitchspeed, msg.yawspeed], 0.004)
    const out = new common.HilActuatorControls()
    out.timeUsec = BigInt(lastUs)
    out.controls = u.concat(new Array(12).fill(0))
    out.mode = 129
    out.flags = BigInt(1)
    send(sock, out, proto)
    frame++
    sensor = null
  }
})

sock.on('close', () => {
  check(frame === Math.round(seconds * 250), `${frame} frames answered`)
  check(splitter.invalidPackages === 0 && splitter.unknownPackagesCount === 0,
    `${splitter.invalidPackages} frames with a wrong checksum, ${splitter.unknownPackagesCount} unknown`)
  check(seen.HIL_SENSOR === frame && seen.HIL_STATE_QUATERNION === frame, 'one HIL_SENSOR a frame')
  check(seen.HIL_GPS === Math.round(seconds * 10), `${seen.HIL_GPS} HIL_GPS`)
  console.log(JSON.stringify({ frames: frame, valid: splitter.validPackages, seen, fails }))
  process.exit(fails.length ? 1 : 0)
})
sock.on('error', e => { console.log(JSON.stringify({ error: String(e) })); process.exit(1) })
