"""Parsing CalculiX result files (format of CalculiX 2.20; no ccx needed)."""

import numpy as np
import pytest

from terramech.fe.tyre.parse import ResultFormatError, nodal_array, read_eigenvalues, read_frd_blocks

DAT = """
     E I G E N V A L U E   O U T P U T

  NODAL   MODE NO    EIGENVALUE                      FREQUENCY
 DIAMETER                                    REAL PART            IMAGINARY PART
                                    (RAD/TIME)      (CYCLES/TIME)   (RAD/TIME)

    2          1   0.1217715E+06   0.3489578E+03   0.5553836E+02   0.0000000E+00
    2          2   0.1217715E+06   0.3489578E+03   0.5553836E+02   0.0000000E+00
    2          3   0.2403467E+06   0.4902517E+03   0.7802598E+02   0.0000000E+00

     P A R T I C I P A T I O N   F A C T O R S

      1   0.1309641E-12  -0.3645527E-11  -0.7377506E+00  -0.6762656E-02   0.2851303E+00  -0.1246422E-11
"""

FRD = """    1C
  100CL  109 55.53835874         3                     2    9MODAL      1
 -4  DISP        4    1
 -5  D1          1    2    1    0
 -5  D2          1    2    2    0
 -5  D3          1    2    3    0
 -5  ALL         1    2    0    0    1ALL
 -1         1 0.00000E+00 1.50000E-01-2.00000E+00
 -1         3-1.00000E+00 2.50000E+00 3.00000E-03
 -3
  100CL  109 55.53835874         3                     2    9MODAL      1
 -4  DISPI       4    1
 -5  D1          1    2    1    0
 -1         2 1.00000E+00 0.00000E+00 0.00000E+00
 -3
 9999
"""


def test_cyclic_eigenvalue_table_frequency_column(tmp_path):
    path = tmp_path / "a.dat"
    path.write_text(DAT)
    table = read_eigenvalues(path)
    np.testing.assert_array_equal(table.diameter, [2, 2, 2])
    np.testing.assert_array_equal(table.mode, [1, 2, 3])
    # frequency [Hz] = omega / 2π, the fifth column
    np.testing.assert_allclose(table.frequency, [55.53836, 55.53836, 78.02598])
    np.testing.assert_allclose(table.frequency * 2 * np.pi, [348.9578, 348.9578, 490.2517], rtol=1e-6)


def test_missing_eigenvalue_table_is_an_error(tmp_path):
    path = tmp_path / "b.dat"
    path.write_text("nothing here\n")
    with pytest.raises(ResultFormatError, match="no eigenvalue output"):
        read_eigenvalues(path)


def test_frd_fixed_width_records_with_touching_negative_numbers(tmp_path):
    path = tmp_path / "a.frd"
    path.write_text(FRD)
    blocks = read_frd_blocks(path)
    assert [b.name for b in blocks] == ["DISP", "DISPI"]
    assert blocks[0].value == pytest.approx(55.53835874)
    arr = nodal_array(blocks[0], 3)
    np.testing.assert_allclose(arr, [[0.0, 0.15, -2.0], [0, 0, 0], [-1.0, 2.5, 0.003]])
    assert read_frd_blocks(path, ("DISPI",))[0].nodes.tolist() == [2]
