// The report page's replay: the robot's recorded body poses (ribo.v1.Trajectory, written by
// `ribo-worker replay`) played back in a three.js scene with the ground, orbit controls, a
// play/pause button and a step slider. Bundled with three.js into report-viewer.js by esbuild
// and inlined into the page, so the page needs no network.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';


// A box's 3x3 row-major rotation in its body's frame, as three.js's quaternion.
function Orientation(values) {
  const q = new THREE.Quaternion();
  if (!values || values.length !== 9) return q;
  const m = new THREE.Matrix4().set(
      values[0], values[1], values[2], 0, values[3], values[4], values[5], 0,
      values[6], values[7], values[8], 0, 0, 0, 0, 1);
  return q.setFromRotationMatrix(m);
}

function BuildRobot(trajectory, scene) {
  const segmentMaterial = new THREE.MeshStandardMaterial({ color: 0xc8ccd4, roughness: 0.7 });
  const motorMaterial = new THREE.MeshStandardMaterial({ color: 0xd62728, roughness: 0.5 });
  const edges = new THREE.LineBasicMaterial({ color: 0x404040 });
  const groups = (trajectory.bodies || []).map((body) => {
    const group = new THREE.Group();
    for (const box of body.boxes || []) {
      const geometry = new THREE.BoxGeometry(box.size[0], box.size[1], box.size[2]);
      const mesh = new THREE.Mesh(geometry, segmentMaterial);
      mesh.position.fromArray(box.center);
      mesh.quaternion.copy(Orientation(box.rotation));
      mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), edges));
      group.add(mesh);
    }
    scene.add(group);
    return group;
  });
  for (const motor of trajectory.motors || []) {
    const body = motor.first_body ?? 0;
    const anchor = motor.first_anchor;
    if (!groups[body] || !anchor) continue;
    const mesh = new THREE.Mesh(new THREE.SphereGeometry(0.12, 16, 12), motorMaterial);
    mesh.position.fromArray(anchor);
    groups[body].add(mesh);
  }
  return groups;
}

function ShowFrame(trajectory, groups, index) {
  const frame = trajectory.frames[index];
  const poses = frame.poses || [];
  groups.forEach((group, b) => {
    const p = poses.slice(7 * b, 7 * b + 7);
    if (p.length < 7) return;
    group.position.set(p[0], p[1], p[2]);
    group.quaternion.set(p[4], p[5], p[6], p[3]);
  });
  return frame.step ?? index;
}

// The replay's terrain, when it is not the flat plane: the heightfield's samples joined by two
// triangles a cell, or a block per step (the top one drawn 50 m long).
function BuildTerrain(trajectory, scene) {
  const terrain = trajectory.terrain;
  if (!terrain) return 'FLAT';
  const material = new THREE.MeshStandardMaterial({ color: 0xb9a98f, side: THREE.DoubleSide });
  if (terrain.kind === 'ROUGH') {
    const n = terrain.samples_per_side;
    const cell = terrain.cell_m;
    const half = ((n - 1) * cell) / 2;
    const positions = new Float32Array(n * n * 3);
    for (let j = 0; j < n; ++j) {
      for (let i = 0; i < n; ++i) {
        const k = j * n + i;
        positions.set([-half + i * cell, -half + j * cell, terrain.heights[k]], 3 * k);
      }
    }
    const indices = [];
    for (let j = 0; j + 1 < n; ++j) {
      for (let i = 0; i + 1 < n; ++i) {
        const a = j * n + i;
        indices.push(a, a + 1, a + n + 1, a, a + n + 1, a + n);
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setIndex(indices);
    geometry.computeVertexNormals();
    scene.add(new THREE.Mesh(geometry, material));
  } else if (terrain.kind === 'STEPS') {
    const steps = terrain.steps || [];
    for (let k = 0; k + 2 < steps.length; k += 3) {
      const begin = steps[k];
      const end = Math.min(steps[k + 1], begin + 50);
      const top = steps[k + 2];
      const block = new THREE.Mesh(new THREE.BoxGeometry(end - begin, 100, top), material);
      block.position.set((begin + end) / 2, 0, top / 2);
      scene.add(block);
    }
  }
  return terrain.kind;
}

function Start() {
  const holder = document.getElementById('replay-view');
  const data = document.getElementById('replay-data');
  if (!holder || !data) return;
  const status = { frames: 0, drawn: 0, error: null, terrain: null };
  window.riboReplay = status;
  try {
    const trajectory = JSON.parse(data.textContent);
    const frames = trajectory.frames || [];
    status.frames = frames.length;
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio);
    renderer.setSize(holder.clientWidth, holder.clientHeight);
    holder.appendChild(renderer.domElement);

    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf4f6f8);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(20, -30, 40);
    scene.add(sun);
    const grid = new THREE.GridHelper(100, 100, 0x99a3ad, 0xd5dade);  // 1 m squares.
    grid.rotation.x = Math.PI / 2;  // The ground is z = 0.
    scene.add(grid);
    status.terrain = BuildTerrain(trajectory, scene);

    const groups = BuildRobot(trajectory, scene);
    if (frames.length) ShowFrame(trajectory, groups, 0);
    const bounds = new THREE.Box3();
    for (const group of groups) bounds.expandByObject(group);
    if (bounds.isEmpty()) bounds.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
    const centre = bounds.getCenter(new THREE.Vector3());
    const size = Math.max(bounds.getSize(new THREE.Vector3()).length(), 5);

    const camera = new THREE.PerspectiveCamera(40, holder.clientWidth / holder.clientHeight, 0.1, 2000);
    camera.up.set(0, 0, 1);
    camera.position.set(centre.x + 0.6 * size, centre.y - 1.0 * size, centre.z + 0.6 * size);
    const controls = new OrbitControls(camera, renderer.domElement);
    controls.target.copy(centre);
    controls.update();

    const slider = document.getElementById('replay-step');
    const label = document.getElementById('replay-label');
    const button = document.getElementById('replay-play');
    if (slider) slider.max = String(Math.max(frames.length - 1, 0));
    let playing = frames.length > 1;
    let index = 0;
    let last = performance.now();
    const every = trajectory.every_steps || 1;
    const stepSeconds = trajectory.time_step_s || 0.01;  // Played in simulated real time.
    const show = (i) => {
      index = i;
      const step = frames.length ? ShowFrame(trajectory, groups, i) : 0;
      if (slider) slider.value = String(i);
      if (label) label.textContent = `step ${step} of ${frames.length ? frames[frames.length - 1].step : 0}`;
    };
    if (button) {
      button.onclick = () => {
        playing = !playing;
        button.textContent = playing ? 'pause' : 'play';
      };
      button.textContent = playing ? 'pause' : 'play';
    }
    if (slider) slider.oninput = () => { playing = false; if (button) button.textContent = 'play'; show(Number(slider.value)); };
    show(0);
    const tick = (now) => {
      if (playing && frames.length > 1 && now - last >= 1000 * every * stepSeconds) {
        last = now;
        show((index + 1) % frames.length);
      }
      controls.update();
      renderer.render(scene, camera);
      status.drawn += 1;
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    window.addEventListener('resize', () => {
      camera.aspect = holder.clientWidth / holder.clientHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(holder.clientWidth, holder.clientHeight);
    });
  } catch (error) {
    status.error = String(error);
    holder.textContent = `The 3D view could not start: ${error}`;
    throw error;
  }
}

if (document.readyState === 'loading') {
  document.addEventListener('DOMContentLoaded', Start);
} else {
  Start();
}
