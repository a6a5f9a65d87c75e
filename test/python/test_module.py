"""The Python module from an installed prefix: the segment tool's labels bit for bit, the keywords,
the errors, the axis and the heights, and the Open3D example (test/python_module_test.sh runs it).

    python3 test_module.py PREFIX WORK_DIR SOURCE_DIR
"""

import os
import re
import subprocess
import sys
import unittest

import numpy as np

import pcl_decoration

PREFIX, WORK, SOURCE = sys.argv[1:4]
BIN = os.path.join(PREFIX, "bin")


def read_pcd(path):
    """The fields of a binary PCD file as a dict of numpy arrays, (N,) or (N, COUNT)."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline().decode("ascii").strip()
            if not line or line.startswith("#"):
                continue
            key, _, value = line.partition(" ")
            header[key] = value.split()
            if key == "DATA":
                break
        assert header["DATA"] == ["binary"], header["DATA"]
        kinds = {("F", "4"): "<f4", ("F", "8"): "<f8", ("U", "4"): "<u4", ("I", "4"): "<i4",
                 ("U", "1"): "u1", ("I", "1"): "i1", ("U", "2"): "<u2", ("I", "2"): "<i2"}
        dtype = np.dtype([(name, kinds[(t, s)]) if c == "1" else (name, kinds[(t, s)], (int(c),))
                          for name, t, s, c in zip(header["FIELDS"], header["TYPE"], header["SIZE"],
                                                   header["COUNT"])])
        data = np.frombuffer(f.read(), dtype=dtype, count=int(header["POINTS"][0]))
    return {name: data[name] for name in dtype.names}


def write_pcd(path, xyz):
    """xyz (N, 3) float32 as a binary PCD file of x y z."""
    xyz = np.ascontiguousarray(xyz, dtype="<f4")
    n = xyz.shape[0]
    header = (f"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {n}\nHEIGHT 1\n"
              f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary\n")
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(xyz.tobytes())


def run_tool(name, *arguments):
    return subprocess.run([os.path.join(BIN, name), *arguments], capture_output=True, text=True)


def tool_labels(cloud, *options):
    """The labels pcl_decoration_segment writes for the PCD file cloud."""
    out = os.path.join(WORK, "tool_labels.pcd")
    run = run_tool("pcl_decoration_segment", cloud, out, *options)
    assert run.returncode == 0, run.stderr
    return read_pcd(out)["label"]


def xyz_of(fields):
    return np.stack([fields["x"], fields["y"], fields["z"]], axis=1)


ARM = os.path.join(WORK, "arm.pcd")


class Module(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        run = run_tool("pcl_decoration_synth", ARM, "--points", "8000")
        assert run.returncode == 0, run.stderr
        cls.xyz = xyz_of(read_pcd(ARM))
        cls.labels = pcl_decoration.segment(cls.xyz)

    def test_imported_from_the_prefix(self):
        self.assertTrue(os.path.realpath(pcl_decoration.__file__).startswith(os.path.realpath(PREFIX)),
                        pcl_decoration.__file__)

    def test_labels_are_the_tools_bit_for_bit(self):
        self.assertEqual(self.labels.dtype, np.uint32)
        self.assertEqual(self.labels.shape, (self.xyz.shape[0],))
        self.assertGreaterEqual(int(self.labels.max()), 1)  # the arm's decoration is found
        np.testing.assert_array_equal(self.labels, tool_labels(ARM))
        # float64 is rounded to float32 as the tool's loader rounds: the same points, the same labels
        np.testing.assert_array_equal(pcl_decoration.segment(self.xyz.astype(np.float64)), self.labels)
        # any memory layout
        np.testing.assert_array_equal(pcl_decoration.segment(np.asfortranarray(self.xyz)), self.labels)

    def test_non_finite_points_as_the_tool(self):
        xyz = self.xyz.copy()
        xyz[::97, 1] = np.nan
        xyz[5::211] = np.inf
        cloud = os.path.join(WORK, "non_finite.pcd")
        write_pcd(cloud, xyz)
        labels = pcl_decoration.segment(xyz)
        np.testing.assert_array_equal(labels, tool_labels(cloud))
        self.assertFalse(labels[~np.isfinite(xyz).all(axis=1)].any())

    def test_keywords_are_the_tools_options(self):
        labels = pcl_decoration.segment(self.xyz, method="template", min_cluster_size=300)
        np.testing.assert_array_equal(labels, tool_labels(ARM, "--method", "template", "--min-cluster-size", "300"))
        self.assertFalse(np.array_equal(labels, self.labels))

    def test_defaults_are_the_libraries(self):
        defaults = pcl_decoration.default_parameters()
        self.assertEqual(defaults["method"], "refined")
        self.assertEqual(defaults["sor_mean_k"], 16)
        self.assertEqual(defaults["axis_method"], "centred")
        self.assertEqual(defaults["segmentation_rule"], "foot-top")
        self.assertIs(defaults["refinement_body_filter"], True)
        self.assertIn("sor_mean_k=16", pcl_decoration.segment.__doc__)
        # every default given back explicitly changes nothing
        np.testing.assert_array_equal(pcl_decoration.segment(self.xyz, **defaults), self.labels)
        self.assertEqual(pcl_decoration.default_axis_parameters()["sample_count"], 400)
        self.assertEqual(pcl_decoration.default_axis_parameters()["repulsion"], 0.35)  # a float field, shortest

    def test_every_field_is_a_keyword(self):
        # The fields of the parameter structs, as their headers declare them: a field added there
        # and not to the module's keyword table fails here.
        def fields(header, struct):
            with open(os.path.join(SOURCE, "include", "pcl_decoration", header)) as f:
                text = f.read()
            body = text[text.index(f"struct {struct}\n"):]
            body = re.sub(r"///<.*", "", re.sub(r"/\*.*?\*/", "", body[:body.index("\n};")], flags=re.S))
            return re.findall(r"^\s*[\w:]+\s+(\w+)\s*[=;]", body, flags=re.M)
        stages = {"axis": ("medial_axis_parameters.h", "MedialAxisParameters"),
                  "segmentation": ("template_decoration_segmentation.h", "TemplateSegmentationParameters"),
                  "base_surface": ("bspline_surface_fitting.h", "BSplineSurfaceParameters"),
                  "refinement": ("height_refinement.h", "HeightRefinementParameters")}
        names = []
        for field in fields("decoration_segmentation_pipeline.h", "DecorationSegmentationParameters"):
            names += [f"{field}_{f}" for f in fields(*stages[field])] if field in stages else [field]
        self.assertEqual(sorted(pcl_decoration.default_parameters()), sorted(names))
        self.assertEqual(sorted(pcl_decoration.default_axis_parameters()), sorted(fields(*stages["axis"])))

    def test_library_errors_are_value_errors_with_its_message(self):
        with self.assertRaises(ValueError) as raised:
            pcl_decoration.segment(self.xyz, sor_mean_k=0)
        self.assertEqual(str(raised.exception), "invalid parameter sor_mean_k = 0 (must be >= 1)")
        # a value only the library refuses: the tool's message, word for word
        run = run_tool("pcl_decoration_segment", ARM, os.path.join(WORK, "refused.pcd"), "--peak-percentile", "2")
        self.assertEqual(run.returncode, 1, run.stderr)
        with self.assertRaises(ValueError) as raised:
            pcl_decoration.segment(self.xyz, refinement_peak_percentile=2.0)
        self.assertEqual("error: " + str(raised.exception), run.stderr.strip())
        with self.assertRaisesRegex(ValueError, "Too few finite points"):
            pcl_decoration.segment(np.full((50, 3), np.nan, dtype=np.float32))

    def test_bad_keywords_raise(self):
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'no_such_parameter'"):
            pcl_decoration.segment(self.xyz, no_such_parameter=1)
        with self.assertRaisesRegex(TypeError, "sor_mean_k must be an int"):
            pcl_decoration.segment(self.xyz, sor_mean_k=1.5)
        with self.assertRaisesRegex(TypeError, "modification must be a bool"):
            pcl_decoration.segment(self.xyz, modification=1)
        with self.assertRaisesRegex(ValueError, "method must be one of 'refined', 'template', not 'bogus'"):
            pcl_decoration.segment(self.xyz, method="bogus")
        with self.assertRaises(TypeError):
            pcl_decoration.segment(self.xyz, 3)
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'axis_step'"):
            pcl_decoration.medial_axis(self.xyz, axis_step=1.0)

    def test_bad_arrays_raise(self):
        for bad in (self.xyz[:, :2], self.xyz[:, 0], self.xyz[None], np.zeros((10, 4), np.float32)):
            with self.assertRaisesRegex(ValueError, r"xyz must have shape \(N, 3\)"):
                pcl_decoration.segment(bad)
        with self.assertRaisesRegex(TypeError, "float32 or float64"):
            pcl_decoration.segment(self.xyz.astype(np.int64))
        with self.assertRaisesRegex(TypeError, "numpy array"):
            pcl_decoration.segment(self.xyz.tolist())
        with self.assertRaises(ValueError):
            pcl_decoration.segment(np.zeros((0, 3), np.float32))
        with self.assertRaisesRegex(ValueError, r"xyz must have shape \(N, 3\)"):
            pcl_decoration.medial_axis(self.xyz[:, :2])

    def test_medial_axis(self):
        axis = pcl_decoration.medial_axis(self.xyz)
        self.assertEqual(axis.dtype, np.float32)
        self.assertEqual(axis.ndim, 2)
        self.assertEqual(axis.shape[1], len(pcl_decoration.AXIS_COLUMNS))
        self.assertGreaterEqual(axis.shape[0], 2)
        self.assertTrue(np.isfinite(axis).all())
        radius = axis[:, pcl_decoration.AXIS_COLUMNS.index("radius")]
        self.assertTrue((radius > 0).all())
        with self.assertRaises(ValueError):
            pcl_decoration.medial_axis(self.xyz, sample_count=0)

    def test_medial_axis_is_the_tools(self):
        out = os.path.join(WORK, "tool_axis.pcd")
        run = run_tool("pcl_decoration_medial_axis", ARM, out)
        self.assertEqual(run.returncode, 0, run.stderr)
        fields = read_pcd(out)
        tool = np.column_stack([fields["x"], fields["y"], fields["z"], fields["tangent"], fields["normal"],
                                fields["binormal"], fields["radius"], fields["arc_length"]])
        np.testing.assert_array_equal(pcl_decoration.medial_axis(self.xyz), tool)
        # a keyword and the tool's option of the same parameter
        run = run_tool("pcl_decoration_medial_axis", ARM, out, "--step", "0.8")
        self.assertEqual(run.returncode, 0, run.stderr)
        fields = read_pcd(out)
        axis = pcl_decoration.medial_axis(self.xyz, step=0.8)
        np.testing.assert_array_equal(axis[:, pcl_decoration.AXIS_COLUMNS.index("arc_length")], fields["arc_length"])
        np.testing.assert_array_equal(axis[:, :3], xyz_of(fields))

    def test_pcl_console_level_is_put_back(self):
        level = pcl_decoration.pcl_console_level()
        self.assertGreater(level, 0)  # importing the module left PCL's console as it was
        pcl_decoration.segment(self.xyz)
        self.assertEqual(pcl_decoration.pcl_console_level(), level)
        with self.assertRaises(ValueError):
            pcl_decoration.medial_axis(self.xyz, sample_count=0)
        self.assertEqual(pcl_decoration.pcl_console_level(), level)
        # while a call runs the console is quiet: a failing call prints nothing on stderr
        code = ("import numpy as np, pcl_decoration\n"
                "try:\n    pcl_decoration.segment(np.full((50, 3), np.nan, dtype=np.float32))\n"
                "except ValueError:\n    pass\n")
        run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertEqual(run.stderr, "")

    def test_heights(self):
        labels, heights = pcl_decoration.segment(self.xyz, return_heights=True)
        np.testing.assert_array_equal(labels, self.labels)
        self.assertEqual(heights.dtype, np.float32)
        self.assertEqual(heights.shape, (self.xyz.shape[0],))
        self.assertTrue(np.isfinite(heights).all())
        self.assertGreater(np.median(heights[labels > 0]), np.median(heights[labels == 0]))
        _, template_heights = pcl_decoration.segment(self.xyz, method="template", return_heights=True)
        self.assertTrue(np.isnan(template_heights).all())

    def test_filled(self):
        labels, filled = pcl_decoration.segment(self.xyz, return_filled=True)
        np.testing.assert_array_equal(labels, self.labels)
        self.assertEqual(filled.dtype, np.float32)
        self.assertEqual(filled.shape[1], 3)
        self.assertGreater(filled.shape[0], 0)  # the decoration's place is filled
        # the segment tool's --filled, bit for bit: the background points (label 0), then these (label 1)
        filled_file = os.path.join(WORK, "filled.pcd")
        run = run_tool("pcl_decoration_segment", ARM, os.path.join(WORK, "filled_labels.pcd"), "--filled", filled_file)
        self.assertEqual(run.returncode, 0, run.stderr)
        tool = read_pcd(filled_file)
        np.testing.assert_array_equal(xyz_of(tool)[tool["label"] == 1], filled)
        np.testing.assert_array_equal(xyz_of(tool)[tool["label"] == 0], self.xyz[labels == 0])
        # with the heights, the filled points come last
        _, heights, filled_too = pcl_decoration.segment(self.xyz, return_heights=True, return_filled=True)
        self.assertEqual(heights.shape, (self.xyz.shape[0],))
        np.testing.assert_array_equal(filled_too, filled)
        with self.assertRaisesRegex(ValueError, "No base surface"):
            pcl_decoration.segment(self.xyz, method="template", return_filled=True)
        with self.assertRaisesRegex(TypeError, "return_filled must be a bool"):
            pcl_decoration.segment(self.xyz, return_filled=1)

    def test_example_colours_a_mesh(self):
        import open3d as o3d
        # A tube of radius 4 and length 40 around z, a raised band (0.5 high) about z = 12, a
        # little noise: a grid of vertices, two triangles per cell.
        rng = np.random.default_rng(3)
        around, along = 100, 120
        theta = np.linspace(0, 2 * np.pi, around, endpoint=False)
        z = np.linspace(0, 40, along)
        t, zz = np.meshgrid(theta, z)
        r = 4 + 0.5 * np.exp(-((zz - 12) / 0.8) ** 4) + rng.normal(0, 0.01, zz.shape)
        vertices = np.stack([r * np.cos(t), r * np.sin(t), zz], axis=-1).reshape(-1, 3)
        i, j = np.meshgrid(np.arange(along - 1), np.arange(around), indexing="ij")
        a, b = i * around + j, i * around + (j + 1) % around
        triangles = np.concatenate([np.stack([a, b, b + around], -1), np.stack([a, b + around, a + around], -1)])
        mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(vertices),
                                         o3d.utility.Vector3iVector(triangles.reshape(-1, 3)))
        source = os.path.join(WORK, "tube.ply")
        target = os.path.join(WORK, "tube_parts.ply")
        self.assertTrue(o3d.io.write_triangle_mesh(source, mesh))
        run = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", "segment_mesh.py"),
                              source, target], capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
        coloured = o3d.io.read_triangle_mesh(target)
        self.assertEqual(len(coloured.vertices), vertices.shape[0])
        self.assertEqual(len(coloured.triangles), len(mesh.triangles))
        rgb = np.asarray(coloured.vertex_colors)
        self.assertEqual(rgb.shape, vertices.shape)
        grey = np.all(np.abs(rgb - 0.7) < 0.01, axis=1)
        band = np.abs(vertices[:, 2] - 12) < 0.5
        self.assertGreater(np.mean(~grey[band]), 0.8)  # the band is coloured
        self.assertGreater(np.mean(grey[np.abs(vertices[:, 2] - 12) > 5]), 0.95)  # the body is grey


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
