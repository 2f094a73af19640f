"""The Baxter-like robot's head screen: a textured quad that shows ``display/image``.

PyBullet's box shapes map a texture onto each face as a single colour, so the screen is a
separate quad mesh with its own texture coordinates, kept on the face of the head's screen
panel as the head pans. TinyRenderer ignores ``changeTexture``, so each distinct picture is
loaded once as a texture and reused when it is shown again (PyBullet cannot unload textures;
past ``MAX_TEXTURES`` distinct pictures the screen keeps its last one and says so).
"""
from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pybullet as p

MAX_TEXTURES = 256
"""Distinct pictures loaded at most (each stays in PyBullet's memory until the world closes)."""
TEXTURE_SIZE = (256, 150)
"""Width and height the picture is resampled to before it becomes a texture."""


class HeadScreen:
    """A screen of ``half_width`` x ``half_height`` (m) at ``offset`` in ``link``'s frame,
    facing the link's +x axis."""

    def __init__(self, client: int, body: int, link: int, offset: tuple[float, float, float],
                 half_width: float, half_height: float, texture_dir: Path) -> None:
        self._client, self._body, self._link = client, body, link
        self._offset = offset
        self._dir = texture_dir
        w, h = half_width, half_height
        vertices = [[0, -w, -h], [0, w, -h], [0, w, h], [0, -w, h]]
        # seen from the front (looking along -x), +y is on the viewer's right; v = 0 is the
        # bottom row of the picture as PyBullet loads it
        uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]
        shape = p.createVisualShape(p.GEOM_MESH, vertices=vertices, indices=[0, 1, 2, 0, 2, 3],
                                    uvs=uvs, normals=[[1, 0, 0]] * 4, rgbaColor=[1, 1, 1, 1],
                                    specularColor=[0, 0, 0], physicsClientId=client)
        self.quad = p.createMultiBody(0, -1, shape, [0, 0, 0], physicsClientId=client)
        self._textures: dict[str, int] = {}
        self._shown: int | None = None
        self.version = 0
        """Counts the pictures shown (a camera that sees the screen must draw it anew)."""
        self.full = False
        self._pose: tuple | None = None
        self.follow()

    def pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The screen's centre and its outward normal, in world coordinates."""
        position, orientation = p.getBasePositionAndOrientation(self.quad,
                                                                physicsClientId=self._client)
        rotation = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        return np.array(position), rotation[:, 0]

    def follow(self) -> None:
        """Put the quad on the head link's screen face (call after the head moved)."""
        state = p.getLinkState(self._body, self._link, computeForwardKinematics=True,
                               physicsClientId=self._client)
        link_pos, link_orn = state[4], state[5]
        pose = p.multiplyTransforms(link_pos, link_orn, self._offset, [0, 0, 0, 1])
        rounded = tuple(round(v, 5) for part in pose for v in part)
        if rounded != self._pose:
            self._pose = rounded
            p.resetBasePositionAndOrientation(self.quad, pose[0], pose[1],
                                              physicsClientId=self._client)

    def show(self, rgb: np.ndarray) -> bool:
        """Show an RGB picture (height x width x 3, uint8); False when no texture was left."""
        from PIL import Image

        picture = Image.fromarray(np.ascontiguousarray(rgb, dtype=np.uint8)).resize(TEXTURE_SIZE)
        data = picture.tobytes()
        key = hashlib.sha1(data).hexdigest()
        texture = self._textures.get(key)
        if texture is None:
            if len(self._textures) >= MAX_TEXTURES:
                self.full = True
                return False
            path = self._dir / f"screen_{key[:16]}.png"
            picture.save(path)
            texture = p.loadTexture(str(path), physicsClientId=self._client)
            self._textures[key] = texture
        if texture != self._shown:
            p.changeVisualShape(self.quad, -1, textureUniqueId=texture,
                                physicsClientId=self._client)
            self._shown = texture
            self.version += 1
        return True
