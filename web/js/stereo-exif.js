/**
 * The focal length a JPEG's EXIF gives: `FocalLengthIn35mmFilm` (tag 0xA405 in the Exif IFD),
 * the 35 mm-equivalent focal length. Only the tag is read here; the core turns it into a camera
 * (`camera_from_35mm_equivalent`: the full frame's diagonal, its range and its SD).
 */

const EXIF_IFD_POINTER = 0x8769;
const FOCAL_35MM = 0xa405;

/** `FocalLengthIn35mmFilm` (millimetres), or null. */
export function focal35mm(bytes) {
  const data = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (data.byteLength < 4 || data.getUint16(0) !== 0xffd8) return null;
  let at = 2;
  while (at + 4 <= data.byteLength) {
    const marker = data.getUint16(at);
    if ((marker & 0xff00) !== 0xff00 || marker === 0xffda) return null;
    const length = data.getUint16(at + 2);
    if (marker === 0xffe1 && length >= 16 && at + 2 + length <= data.byteLength && isExif(data, at + 4)) {
      return fromTiff(data, at + 10, length - 8);
    }
    at += 2 + length;
  }
  return null;
}

/** True when `Exif\0\0` starts at `at`. */
function isExif(data, at) {
  return [0x45, 0x78, 0x69, 0x66, 0, 0].every((byte, i) => data.getUint8(at + i) === byte);
}

/** Reads the tag from a TIFF structure of `size` bytes starting at `base`. */
function fromTiff(data, base, size) {
  const order = data.getUint16(base);
  if (order !== 0x4949 && order !== 0x4d4d) return null;
  const little = order === 0x4949;
  const inside = (offset, bytes) => offset >= 0 && offset + bytes <= size;
  const u16 = (offset) => (inside(offset, 2) ? data.getUint16(base + offset, little) : null);
  const u32 = (offset) => (inside(offset, 4) ? data.getUint32(base + offset, little) : null);
  /** The value field's offset of `tag` in the IFD at `ifd`, or null. */
  const find = (ifd, tag) => {
    const count = u16(ifd);
    if (count === null) return null;
    for (let i = 0; i < count; i++) {
      const entry = ifd + 2 + i * 12;
      if (u16(entry) === tag) return entry + 8;
    }
    return null;
  };
  const ifd0 = u32(4);
  const pointer = ifd0 === null ? null : find(ifd0, EXIF_IFD_POINTER);
  const exifIfd = pointer === null ? null : u32(pointer);
  const value = exifIfd === null ? null : find(exifIfd, FOCAL_35MM);
  return value === null ? null : u16(value);
}
