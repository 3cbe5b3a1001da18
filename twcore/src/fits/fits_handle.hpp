#pragma once
// RAII owner of a CFITSIO fitsfile* and the status checks around it. Private
// to twcore_fits: CFITSIO types never appear in a public header.
#include <fitsio.h>

#include <filesystem>
#include <string>

namespace twcore::detail {

// "CFITSIO 107: tried to move past end of file", for error messages.
std::string cfitsio_text(int status);

// fits_write_chksum without the time stamps CFITSIO writes in the comments
// ("HDU checksum updated 2024-05-01T..."): the same DATASUM and CHECKSUM
// values (FITS checksum convention, Seaman et al. 2002), so that identical
// maps are identical bytes. Same calling convention as fits_write_chksum.
int write_checksum_cards(fitsfile* f, int* status);

class FitsHandle {
 public:
  // Opens an existing file read-only, without CFITSIO's extended filename
  // syntax (so "[" or "+" in a user's path are taken literally). Compressed
  // (.gz) files are decompressed in memory by CFITSIO.
  static FitsHandle open_read(const std::filesystem::path& path);
  // Creates a new file; fails if it exists. Messages name `label` (the final
  // output path when `path` is its temporary), or `path` if label is empty.
  static FitsHandle create(const std::filesystem::path& path, const std::string& label = "");

  FitsHandle(FitsHandle&& other) noexcept;
  FitsHandle& operator=(FitsHandle&&) = delete;
  FitsHandle(const FitsHandle&) = delete;
  FitsHandle& operator=(const FitsHandle&) = delete;
  ~FitsHandle();

  // Closes (flushing buffers); throws on a failed close. Idempotent.
  void close();

  fitsfile* get() const { return fptr_; }
  const std::string& name() const { return name_; }

  // Throws InputError "<file>: <what>: CFITSIO <status>: <text>" when status != 0.
  void check(int status, const std::string& what) const;

 private:
  FitsHandle(fitsfile* fptr, std::string name) : fptr_(fptr), name_(std::move(name)) {}
  fitsfile* fptr_ = nullptr;
  std::string name_;
};

}  // namespace twcore::detail
