"""The PNG pictures of a PDF document (the assembly guide's), embedded as the PNG compresses its
pixels, read back by independent readers: poppler's raster of the page and its image extractor,
and pypdf's decoder. Each must give the picture's own pixels."""

from __future__ import annotations

import io
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

from fabkit.exporters.pdf import document_pdf, png_stream
from fabkit.generators.document import Document, Figure
from tests.pdf_pages import first_page

needs_poppler = pytest.mark.skipif(
    shutil.which("pdftoppm") is None or shutil.which("pdfimages") is None, reason="needs poppler"
)


def _picture(width: int = 96, height: int = 64, mode: str = "RGB", **save) -> bytes:
    """A picture whose every row differs (a shift of one scanline, or a wrong row length, shows
    at once): a colour ramp across, another down, a diagonal stripe."""
    y, x = np.mgrid[0:height, 0:width]
    rgb = np.stack([x * 255 // (width - 1), y * 255 // (height - 1), ((x + 2 * y) % 17) * 15], axis=-1)
    image = Image.fromarray(rgb.astype(np.uint8), "RGB").convert(mode)
    buf = io.BytesIO()
    image.save(buf, format="PNG", **save)
    return buf.getvalue()


def _pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def _guide(*pictures: bytes) -> bytes:
    doc = Document("pictures", "A4", {}, [Figure(p, max_height_mm=60.0) for p in pictures])
    return document_pdf(doc)


def test_an_rgb_png_is_read_as_its_size_and_compressed_pixels():
    png = png_stream(_picture(96, 64))
    assert png is not None
    assert (png.width, png.height) == (96, 64)
    # the data inflates to the scanlines: one filter byte, then 3 bytes a pixel, a row
    import zlib

    assert len(zlib.decompress(png.data)) == 64 * (1 + 3 * 96)


def _interlaced() -> bytes:
    """A PNG whose header says Adam7 interlacing (Pillow writes none): its header's interlace
    byte set, the chunk's checksum made again."""
    import struct
    import zlib

    data = bytearray(_picture())
    start = 8 + 8  # signature, then IHDR's length and type
    data[start + 12] = 1  # width, height, depth, colour type, compression, filter, interlace
    crc = zlib.crc32(bytes(data[start - 4 : start + 13]))
    data[start + 13 : start + 17] = struct.pack(">I", crc)
    return bytes(data)


@pytest.mark.parametrize(
    "picture",
    [_picture(mode="RGBA"), _picture(mode="L"), _picture(mode="P"), _interlaced(), b"GIF89a not a png"],
    ids=["rgba", "grey", "palette", "interlaced", "not-png"],
)
def test_only_8_bit_rgb_progressive_pngs_are_embedded_as_they_are(picture):
    assert png_stream(picture) is None


@pytest.mark.parametrize("mode", ["RGBA", "L", "P"])
def test_other_pictures_are_left_to_reportlab(mode):
    from pypdf import PdfReader

    picture = _picture(mode=mode)
    image = PdfReader(io.BytesIO(_guide(picture))).pages[0].images[0].image
    assert np.array_equal(np.asarray(image.convert("RGB")), _pixels(picture))


def test_pypdf_decodes_the_embedded_picture_to_its_pixels():
    from pypdf import PdfReader

    picture = _picture(120, 45)
    image = PdfReader(io.BytesIO(_guide(picture))).pages[0].images[0].image
    assert np.array_equal(np.asarray(image.convert("RGB")), _pixels(picture))


@needs_poppler
def test_poppler_extracts_the_embedded_picture_with_its_pixels(tmp_path):
    picture = _picture(97, 61)  # an odd width: rows of a length no power of two
    (tmp_path / "guide.pdf").write_bytes(_guide(picture))
    subprocess.run(["pdfimages", "-png", str(tmp_path / "guide.pdf"), str(tmp_path / "img")], check=True)
    extracted = sorted(tmp_path.glob("img-*.png"))
    assert len(extracted) == 1
    assert np.array_equal(_pixels(extracted[0].read_bytes()), _pixels(picture))


@needs_poppler
def test_the_page_shows_the_picture_as_reportlab_would_draw_it(tmp_path):
    """The same picture in the same box, once embedded from the PNG's data and once decoded and
    compressed again by reportlab's own Image: poppler rasterises the two pages alike."""
    from reportlab.lib.units import mm
    from reportlab.platypus import Image as RLImage
    from reportlab.platypus import SimpleDocTemplate

    from fabkit.exporters.pdf import _figure

    picture = _picture(150, 90)
    ours = _figure(picture, 174.0, 60.0)
    assert png_stream(picture) is not None and not isinstance(ours, RLImage)
    (tmp_path / "ours.pdf").write_bytes(_guide(picture))
    # the guide's page: A4, 18 mm side margins, 16 mm top and bottom
    margins = {"leftMargin": 18 * mm, "rightMargin": 18 * mm, "topMargin": 16 * mm, "bottomMargin": 16 * mm}
    with open(tmp_path / "theirs.pdf", "wb") as f:
        SimpleDocTemplate(f, pagesize=(210 * mm, 297 * mm), **margins).build(
            [RLImage(io.BytesIO(picture), width=ours.drawWidth, height=ours.drawHeight)]
        )
    pages = [first_page(tmp_path / f"{name}.pdf", 100) for name in ("ours", "theirs")]
    assert pages[0].shape == pages[1].shape
    assert np.array_equal(pages[0], pages[1])
    assert (pages[0] < 250).any()  # the picture is on the page


def test_a_picture_drawn_twice_is_stored_once():
    from pypdf import PdfReader

    picture = _picture()
    reader = PdfReader(io.BytesIO(_guide(picture, picture, _picture(50, 40))))
    images = {
        obj.idnum
        for page in reader.pages
        for obj in page["/Resources"].get("/XObject", {}).values()
        if obj.get_object()["/Subtype"] == "/Image"
    }
    assert len(images) == 2
