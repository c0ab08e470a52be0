"""Test-data readers: units from the header, several curves per file, and errors that name the file line."""

import math

import numpy as np
import pytest

from terramech.identify import (DataFileError, PlateCurve, ShearCurve, read_plate_curves, read_shear_curves,
                                write_plate_curves)


def _write(tmp_path, text, name="data.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_units_in_the_header_are_converted_to_si(tmp_path):
    mm = _write(tmp_path, "sinkage_mm,pressure_kPa\n0,0\n10,50\n20,80\n", "mm.csv")
    si = _write(tmp_path, "sinkage_m,pressure_Pa\n0,0\n0.01,50000\n0.02,80000\n", "si.csv")
    a = read_plate_curves(mm, width=0.15, length=0.3048)[0]
    b = read_plate_curves(si, width=0.15, length=0.3048)[0]
    np.testing.assert_allclose(a.sinkage, b.sinkage, rtol=1e-15)
    np.testing.assert_allclose(a.pressure, b.pressure, rtol=1e-15)
    assert (a.width, a.length) == (0.15, 0.3048)


def test_finite_element_bevameter_format_with_two_plates_gives_two_curves(tmp_path):
    # the columns the virtual bevameter of the FE workflow writes
    text = "sinkage_m,pressure_Pa,plate_width_m,plate_length_m\n" + "".join(
        f"{z},{1e6 * z},{b},{ell}\n" for b, ell in ((0.15, 0.3048), (0.3, 0.6)) for z in (0.0, 0.01, 0.02, 0.04))
    curves = read_plate_curves(_write(tmp_path, text))
    assert [(c.width, c.length) for c in curves] == [(0.15, 0.3048), (0.3, 0.6)]
    assert all(c.sinkage.size == 4 for c in curves)
    assert curves[1].lines == (6, 7, 8, 9)


def test_extra_columns_of_a_simulation_output_are_skipped(tmp_path):
    text = "time_s,sinkage_m,pressure_Pa,plate_width_m,plate_length_m,reaction_N\n0.1,0.01,1e4,0.15,0.3048,457\n" \
           "0.2,0.02,2e4,0.15,0.3048,914\n"
    c = read_plate_curves(_write(tmp_path, text))[0]
    np.testing.assert_allclose(c.pressure, [1e4, 2e4])


def test_plate_sides_are_sorted_and_load_becomes_pressure(tmp_path):
    text = "z_cm,load_kN,plate_width_cm,plate_length_cm\n1,1.5,60,30\n2,2.7,60,30\n"
    c = read_plate_curves(_write(tmp_path, text))[0]
    assert (c.width, c.length) == (0.3, 0.6)
    np.testing.assert_allclose(c.pressure, [1500 / 0.18, 2700 / 0.18], rtol=1e-12)
    assert c.bekker_width == 0.3


def test_circular_plate_uses_radius_as_bekker_width(tmp_path):
    c = read_plate_curves(_write(tmp_path, "sinkage_mm,pressure_psi,plate_diameter_in\n5,10,8\n10,15,8\n"))[0]
    assert c.shape == "circle"
    assert c.bekker_width == pytest.approx(4 * 0.0254)
    assert c.pressure[0] == pytest.approx(10 * 6894.757293168)


def test_curve_label_column_separates_repeated_tests_of_one_plate(tmp_path):
    text = "# two repeats\ncurve,sinkage_mm,pressure_kPa\nA,1,10\nA,2,20\nB,1,11\nB,2,19\n"
    curves = read_plate_curves(_write(tmp_path, text), width=0.1, length=0.2)
    assert len(curves) == 2 and "B" in curves[1].label


def test_shear_file_groups_by_normal_pressure(tmp_path):
    text = "displacement_mm,shear_stress_kPa,normal_pressure_kPa\n" + "".join(
        f"{j},{p / 2 * (1 - math.exp(-j / 10))},{p}\n" for p in (10, 30) for j in (1, 5, 20))
    curves = read_shear_curves(_write(tmp_path, text))
    assert [c.normal_pressure for c in curves] == [10e3, 30e3]
    assert curves[0].displacement[1] == pytest.approx(0.005)


def test_written_curves_read_back_identically(tmp_path):
    z = np.array([0.0, 0.01, 0.02])
    curves = [PlateCurve(z, 1e5 * z, 0.15, 0.3048), PlateCurve(z, 2e5 * z, 0.3, 0.6)]
    write_plate_curves(tmp_path / "w.csv", curves)
    back = read_plate_curves(tmp_path / "w.csv")
    for a, b in zip(curves, back):
        np.testing.assert_allclose(a.pressure, b.pressure, rtol=1e-9)
        assert (a.width, a.length) == (b.width, b.length)


# ------------------------------------------------------------------------------------------------- bad files
BAD_PLATE_FILES = [
    # (file text, line the error must name, words the message must contain)
    ("sinkage_mm,plate_width_m,plate_length_m\n1,0.1,0.2\n", 1, "missing column pressure"),
    ("# comment\nsinkage_mm,pressure_kPa\n1,10\n", 2, "no plate size"),
    ("sinkage_furlong,pressure_kPa\n1,10\n", 1, "unknown length unit 'furlong'"),
    ("sinkage_mm,pressure_kg\n1,10\n", 1, "unknown pressure unit 'kg'"),
    ("sinkage,pressure_kPa\n1,10\n", 1, "has no unit"),
    ("depth_mm,pressure_kPa\n1,10\n", 1, "skipped: 'depth_mm'"),
    ("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0.1,0.2\n3,20,0.1,0.2\n2,25,0.1,0.2\n", 4,
     "does not increase"),
    ("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0.1,0.2\n2,-5,0.1,0.2\n", 3, "negative"),
    ("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0.1,0.2\n\n2,nan,0.1,0.2\n", 4, "finite"),
    ("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0.1,0.2\n2,abc,0.1,0.2\n", 3, "not a number"),
    ("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0.1,0.2\n2,20,0.1\n", 3, "3 values"),
    ("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0.1,0.2\n2,20,0.1,0.2\n5,20,0.3,0.4\n", 4,
     "at least 2 points"),
    ("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0,0.2\n2,20,0,0.2\n", 2, "positive"),
]


@pytest.mark.parametrize("text,line,words", BAD_PLATE_FILES)
def test_bad_plate_file_error_names_the_line(tmp_path, text, line, words):
    path = _write(tmp_path, text)
    with pytest.raises(DataFileError) as info:
        read_plate_curves(path)
    assert info.value.line == line
    assert f"line {line}:" in str(info.value) and str(path) in str(info.value)
    assert words in str(info.value)


@pytest.mark.parametrize("text,line,words", [
    ("displacement_mm,shear_stress_kPa\n1,2\n2,3\n", 1, "normal_pressure"),
    ("displacement_mm,shear_stress_kPa,normal_pressure_kPa\n1,2,10\n1,3,10\n", 3, "does not increase"),
    ("displacement_mm,shear_stress_kPa,normal_pressure_kPa\n1,2,10\n2,inf,10\n", 3, "finite"),
    ("displacement_mm,shear_stress_kN,normal_pressure_kPa\n1,2,10\n", 1, "unknown pressure unit 'kN'"),
])
def test_bad_shear_file_error_names_the_line(tmp_path, text, line, words):
    with pytest.raises(DataFileError) as info:
        read_shear_curves(_write(tmp_path, text))
    assert info.value.line == line and words in str(info.value)


def test_empty_and_missing_files_are_reported(tmp_path):
    with pytest.raises(DataFileError, match="empty"):
        read_plate_curves(_write(tmp_path, "# nothing\n\n"))
    with pytest.raises(DataFileError, match="cannot be read"):
        read_plate_curves(tmp_path / "absent.csv")


def test_curves_built_in_code_are_checked_too():
    with pytest.raises(DataFileError, match="increase"):
        PlateCurve([0.0, 0.02, 0.01], [0.0, 1.0, 2.0], 0.1, 0.2)
    with pytest.raises(DataFileError, match="normal pressure"):
        ShearCurve([0.01, 0.02], [1.0, 2.0], -5.0)
