#include "fits/fits_handle.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "twcore/error.hpp"

namespace twcore::detail {

std::string cfitsio_text(int status) {
  const int saved_errno = errno;  // the system's reason, for a failed write
  char text[FLEN_STATUS] = {};
  fits_get_errstatus(status, text);
  // CFITSIO keeps a stack of detailed messages; the status text suffices for
  // a one-line error, so the stack is cleared rather than left to grow.
  fits_clear_errmsg();
  std::string out = "CFITSIO " + std::to_string(status) + ": " + text;
  if (status == END_OF_FILE) out += "; the file looks truncated";
  if ((status == WRITE_ERROR || status == FILE_NOT_CLOSED) && saved_errno != 0)
    out += std::string(": ") + std::strerror(saved_errno);
  return out;
}

namespace {

// Every HDU's data must lie inside the file, checked before anything reads,
// checksums or allocates for it: a header claiming a 1e6 x 1e6 image in a
// 200 kB file once kept CFITSIO's checksum busy for minutes, and 20000^2
// planes allocated gigabytes. The size is CFITSIO's logical file size (the
// inflated size of a compressed file).
void check_hdu_extents(const FitsHandle& f) {
  const LONGLONG size = f.get()->Fptr->logfilesize;
  for (int k = 1;; ++k) {
    int status = 0;
    int type = 0;
    fits_movabs_hdu(f.get(), k, &type, &status);
    if (status == END_OF_FILE || status == BAD_HDU_NUM) {
      fits_clear_errmsg();
      break;
    }
    f.check(status, "reading the header of HDU " + std::to_string(k));
    LONGLONG head = 0, data = 0, end = 0;
    fits_get_hduaddrll(f.get(), &head, &data, &end, &status);
    f.check(status, "HDU " + std::to_string(k) + ": reading its extent");
    if (end > size) {
      char extname[FLEN_VALUE] = "";
      int s2 = 0;
      fits_read_key(f.get(), TSTRING, "EXTNAME", extname, nullptr, &s2);
      if (s2 != 0) fits_clear_errmsg();
      throw InputError(f.name() + ": HDU " + std::to_string(k) + (extname[0] ? std::string(" (") + extname + ")" : "") +
                       ": its header claims " + std::to_string(end - data) +
                       " bytes of data, more than the file holds (" +
                       std::to_string(std::max<LONGLONG>(0, size - data)) +
                       " bytes after the header): truncated, or a damaged NAXISn/BITPIX");
    }
  }
  int status = 0;
  fits_movabs_hdu(f.get(), 1, nullptr, &status);
  f.check(status, "returning to the primary HDU");
}

}  // namespace

FitsHandle FitsHandle::open_read(const std::filesystem::path& path) {
  int status = 0;
  fitsfile* fptr = nullptr;
  fits_open_diskfile(&fptr, path.c_str(), READONLY, &status);
  if (status != 0) {
    throw InputError(path.string() + ": cannot open as FITS (" + cfitsio_text(status) + ")");
  }
  FitsHandle f(fptr, path.string());
  check_hdu_extents(f);
  return f;
}

FitsHandle FitsHandle::create(const std::filesystem::path& path, const std::string& label) {
  const std::string name = label.empty() ? path.string() : label;
  int status = 0;
  fitsfile* fptr = nullptr;
  fits_create_diskfile(&fptr, path.c_str(), &status);
  if (status != 0) {
    throw InputError(name + ": cannot create FITS file " + path.filename().string() + " (" +
                     cfitsio_text(status) + ")");
  }
  return FitsHandle(fptr, name);
}

int write_checksum_cards(fitsfile* f, int* status) {
  if (*status != 0) return *status;
  // DATASUM first (the data's sum does not depend on the header), then
  // CHECKSUM as sixteen zeros, the whole HDU's sum, and its complement
  // encoded into CHECKSUM, which makes the HDU sum to -0 (the convention's
  // test); the cards' comments never change.
  unsigned long datasum = 0, hdusum = 0;
  fits_get_chksum(f, &datasum, &hdusum, status);
  fits_update_key_str(f, "DATASUM", std::to_string(datasum).c_str(), "data unit checksum", status);
  fits_update_key_str(f, "CHECKSUM", "0000000000000000", "HDU checksum", status);
  fits_set_hdustruc(f, status);
  fits_get_chksum(f, &datasum, &hdusum, status);
  char encoded[17] = {};
  fits_encode_chksum(hdusum, TRUE, encoded);
  fits_modify_key_str(f, "CHECKSUM", encoded, "&", status);
  return *status;
}

FitsHandle::FitsHandle(FitsHandle&& other) noexcept
    : fptr_(std::exchange(other.fptr_, nullptr)), name_(std::move(other.name_)) {}

FitsHandle::~FitsHandle() {
  if (fptr_ != nullptr) {
    int status = 0;
    fits_close_file(fptr_, &status);
    if (status != 0) fits_clear_errmsg();
  }
}

void FitsHandle::close() {
  if (fptr_ == nullptr) return;
  int status = 0;
  fits_close_file(std::exchange(fptr_, nullptr), &status);
  check(status, "closing the file");
}

void FitsHandle::check(int status, const std::string& what) const {
  if (status != 0) throw InputError(name_ + ": " + what + " (" + cfitsio_text(status) + ")");
}

}  // namespace twcore::detail
