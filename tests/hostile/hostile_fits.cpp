// Hostile FITS map sets for `twmock measure`. The files are laid out byte by
// byte from the FITS standard 4.0 (Sects. 3.1-3.3, 4.1, 4.4: 2880-byte
// blocks, 80-character cards, mandatory XTENSION/BITPIX/NAXISn/PCOUNT/GCOUNT
// keywords, big-endian IEEE data), as twmock's maps are (docs/FORMATS.md),
// with one thing made wrong. Every size a header claims is checked against
// the file before anything reads, checksums or allocates for it.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>

#include "hostile_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using hostile::check_rejected;

namespace {

std::string card(const std::string& key, const std::string& value) {
  std::string c = key;
  c.resize(8, ' ');
  c += "= ";
  std::string v = value;
  if (v.size() < 20 && v[0] != '\'') v.insert(0, 20 - v.size(), ' ');
  c += v;
  c.resize(80, ' ');
  return c;
}
std::string str(const std::string& s) { return "'" + s + "'"; }

struct Hdu {
  std::string extname;      // empty: the primary
  std::vector<long> naxes;  // as claimed in the header
  std::vector<std::string> cards;
  std::vector<double> data;  // written as big-endian doubles
  std::string bitpix = "-64";
};

std::string block_padded(std::string s, char pad) {
  s.append((2880 - s.size() % 2880) % 2880, pad);
  return s;
}

std::string fits(const std::vector<Hdu>& hdus) {
  std::string out;
  for (const Hdu& h : hdus) {
    std::string head;
    if (h.extname.empty()) {
      head += card("SIMPLE", "T");
    } else {
      head += card("XTENSION", str("IMAGE"));
    }
    head += card("BITPIX", h.bitpix);
    head += card("NAXIS", std::to_string(h.naxes.size()));
    for (std::size_t k = 0; k < h.naxes.size(); ++k)
      head += card("NAXIS" + std::to_string(k + 1), std::to_string(h.naxes[k]));
    if (h.extname.empty()) {
      head += card("EXTEND", "T");
    } else {
      head += card("PCOUNT", "0") + card("GCOUNT", "1") + card("EXTNAME", str(h.extname));
    }
    for (const auto& c : h.cards) head += c;
    std::string end = "END";
    end.resize(80, ' ');
    out += block_padded(head + end, ' ');
    std::string data;
    for (const double v : h.data) {
      std::uint64_t u = 0;
      std::memcpy(&u, &v, 8);
      for (int b = 7; b >= 0; --b) data.push_back(static_cast<char>((u >> (8 * b)) & 0xff));
    }
    if (!data.empty()) out += block_padded(data, '\0');
  }
  return out;
}

// A valid 7x7 map set: geometry in the primary, FLUX and VEL with a WCS.
std::vector<Hdu> valid_maps() {
  std::vector<double> flux(49), vel(49);
  for (int k = 0; k < 49; ++k) {
    const int ix = k % 7, iy = k / 7;
    flux[k] = std::exp(-0.1 * ((ix - 3) * (ix - 3) + (iy - 3) * (iy - 3)));
    vel[k] = 20.0 * (ix - 3) + 5.0 * (iy - 3);
  }
  const std::vector<std::string> wcs = {card("CRPIX1", "4.0"),         card("CRPIX2", "4.0"),
                                        card("CDELT1", "0.4"),         card("CDELT2", "0.4"),
                                        card("CUNIT1", str("arcsec")), card("CUNIT2", str("arcsec"))};
  Hdu primary{"",
              {},
              {card("PA", "90.0"), card("INCL", "45.0"), card("DISTMPC", "100.0"), card("SPAXSIZE", "0.4")},
              {}};
  Hdu f{"FLUX", {7, 7}, wcs, flux};
  Hdu v{"VEL", {7, 7}, wcs, vel};
  v.cards.push_back(card("BUNIT", str("km/s")));
  return {primary, f, v};
}

struct Case {
  const char* what;
  std::function<std::string()> bytes;
  std::vector<std::string> message;
  std::vector<std::string> extra = {};
};

std::string edited(const std::function<void(std::vector<Hdu>&)>& edit) {
  std::vector<Hdu> h = valid_maps();
  edit(h);
  return fits(h);
}

// An extension whose header claims `naxes` but which carries no data.
Hdu claiming(const std::string& name, std::vector<long> naxes) {
  return Hdu{name, std::move(naxes), {card("CRPIX1", "1.0"), card("CRPIX2", "1.0")}, {}};
}

}  // namespace

TEST_CASE("hostile FITS map sets are refused with one line naming the file and the HDU or card",
          "[hostile][fits]") {
  const std::vector<Case> cases = {
      {"a 200 kB file whose VEL claims 1e6 x 1e6 (once minutes in CFITSIO's checksum)",
       [] {
         std::vector<Hdu> h = valid_maps();
         h[2] = claiming("VEL", {1000000, 1000000});
         h[2].cards.push_back(card("CHECKSUM", str("0000000000000000")));
         h[2].cards.push_back(card("DATASUM", str("0")));
         return block_padded(fits(h) + std::string(200000, '\0'), '\0');
       },
       {"m.fits: HDU 3 (VEL): its header claims 8000000000640 bytes of data, more than the file holds"}},
      {"FLUX and VEL claiming 20000^2 with an extension after them (once 3 GB allocated)",
       [] {
         std::vector<Hdu> h = valid_maps();
         h[1] = claiming("FLUX", {20000, 20000});
         h[2] = claiming("VEL", {20000, 20000});
         h.push_back(Hdu{"SIGMA", {7, 7}, {}, std::vector<double>(49, 1.0)});
         return fits(h);
       },
       {"m.fits: HDU 2 (FLUX): its header claims 3200002560 bytes of data"}},
      {"FLUX claiming 40000^2 (once \"internal error: std::bad_alloc\")",
       [] { return edited([](std::vector<Hdu>& h) {
              h[1] = claiming("FLUX", {40000, 40000});
            }); },
       {"HDU 2 (FLUX): its header claims 12800001600 bytes"}},
      {"VEL with NAXIS = 5",
       [] { return edited([](std::vector<Hdu>& h) {
              h[2].naxes = {7, 7, 1, 1, 1};
            }); },
       {"HDU VEL has NAXIS = 5: expected a 2-D image or a 3-D stack"}},
      {"VEL with NAXIS = 1",
       [] { return edited([](std::vector<Hdu>& h) { h[2].naxes = {49}; }); },
       {"HDU VEL has NAXIS = 1"}},
      {"VEL with NAXIS1 = -5",
       [] { return edited([](std::vector<Hdu>& h) {
              h[2].naxes = {-5, 7};
            }); },
       {"m.fits: reading the header of HDU 3", "illegal NAXISn keyword value"}},
      {"VEL with BITPIX = 7",
       [] { return edited([](std::vector<Hdu>& h) { h[2].bitpix = "7"; }); },
       {"m.fits: reading the header of HDU 3", "illegal BITPIX keyword value"}},
      {"FLUX 7x7 and VEL 7x6",
       [] {
         return edited([](std::vector<Hdu>& h) {
           h[2].naxes = {7, 6};
           h[2].data.resize(42);
         });
       },
       {"HDU VEL is 7x6 but HDU FLUX is 7x7"}},
      {"no VEL extension",
       [] { return edited([](std::vector<Hdu>& h) { h.pop_back(); }); },
       {"m.fits: cannot tell the layout", "the file has: FLUX"}},
      {"PA = 1e300 (once accepted)",
       [] { return edited([](std::vector<Hdu>& h) { h[0].cards[0] = card("PA", "1E300"); }); },
       {"m.fits: PA (card or pa_disk_deg) = 1e+300: expected a value in [-360, 360] deg"}},
      {"INCL = 95",
       [] { return edited([](std::vector<Hdu>& h) { h[0].cards[1] = card("INCL", "95.0"); }); },
       {"INCL (card or incl_deg) = 95: expected a value in [0, 90] deg"}},
      {"INCL = 'edge-on'",
       [] { return edited([](std::vector<Hdu>& h) { h[0].cards[1] = card("INCL", str("edge-on")); }); },
       {"card INCL: expected a number"}},
      {"DISTMPC = 0",
       [] { return edited([](std::vector<Hdu>& h) { h[0].cards[2] = card("DISTMPC", "0.0"); }); },
       {"distance 0"}},
      {"SPAXSIZE = 1e-300",
       [] { return edited([](std::vector<Hdu>& h) { h[0].cards[3] = card("SPAXSIZE", "1E-300"); }); },
       {"spaxel size (SPAXSIZE, WCS or spaxel_arcsec) = 1e-300"}},
      {"CRPIX1 = 1e30",
       [] {
         return edited([](std::vector<Hdu>& h) {
           h[1].cards[0] = card("CRPIX1", "1E30");
           h[2].cards[0] = card("CRPIX1", "1E30");
         });
       },
       {"centre x (CRPIX1 - 1 or centre_x_pix) = 1e+30"}},
      {"NBINS = -7 (once accepted)",
       [] { return edited([](std::vector<Hdu>& h) { h[0].cards.push_back(card("NBINS", "-7")); }); },
       {"NBINS = -7: expected a value in [0, 49]"}},
      {"SEEING = -1",
       [] { return edited([](std::vector<Hdu>& h) { h[0].cards.push_back(card("SEEING", "-1.0")); }); },
       {"SEEING = -1"}},
      {"a LOSVD cube with CDELT3 = 1e-300 (once MK's Omega_p = 0 labelled ok)",
       [] {
         return edited([](std::vector<Hdu>& h) {
           Hdu cube{"LOSVD",
                    {7, 7, 3},
                    {card("CRVAL3", "0.0"), card("CDELT3", "1E-300"), card("CRPIX3", "1.0")},
                    std::vector<double>(147, 1.0)};
           h.push_back(cube);
         });
       },
       {"LOSVD channel width (CDELT3) = 1e-300"}},
      {"a LOSVD cube spanning more than the speed of light",
       [] {
         return edited([](std::vector<Hdu>& h) {
           h.push_back(Hdu{"LOSVD",
                           {7, 7, 3},
                           {card("CRVAL3", "2E5"), card("CDELT3", "1E5"), card("CRPIX3", "1.0")},
                           std::vector<double>(147, 1.0)});
         });
       },
       {"LOSVD upper velocity edge (CRVAL3, CDELT3, NAXIS3)"}},
      {"VEL in furlongs per fortnight",
       [] {
         return edited(
             [](std::vector<Hdu>& h) { h[2].cards.back() = card("BUNIT", str("furlong/fortnight")); });
       },
       {"furlong/fortnight"}},
      {"a file cut after VEL's header",
       [] { return fits(valid_maps()).substr(0, 4 * 2880); },
       {"m.fits: HDU 3 (VEL): its header claims 2880 bytes of data, more than the file holds (0 bytes"}},
      {"a file cut off the block size",
       [] { return fits(valid_maps()).substr(0, 3 * 2880 + 100); },
       {"m.fits: truncated FITS file"}},
      {"not a FITS file",
       [] { return std::string("SIMPLY NOT FITS") + std::string(2865, ' '); },
       {"m.fits: not a FITS file"}},
      {"a header with no END card",
       [] { return std::string("SIMPLE  =                    T") + std::string(2880 * 20 - 30, ' '); },
       {"m.fits: cannot open as FITS"}},
      {"gzip bytes that are no gzip stream",
       [] { return std::string("\x1f\x8b\x08\x00", 4) + std::string(3000, '\x55'); },
       {"m.fits: cannot open as FITS", "error uncompressing"}},
      {"--offsets 1e308 (once an overflowing double -> int conversion)",
       [] { return fits(valid_maps()); },
       {"--offsets 1e+308: offsets must be non-zero and within 1e6 arcsec"},
       {"--offsets", "1e308"}},
  };
  twmock_test::ScratchDir dir("hostile-fits");
  for (const Case& c : cases) {
    INFO(c.what);
    hostile::write_file(dir / "m.fits", c.bytes());
    std::vector<std::string> args = {"measure", "m.fits", "--out", "out"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    check_rejected(hostile::run(args, dir.path()), c.message);
    CHECK_FALSE(fs::exists(dir / "out" / "results.csv"));
    fs::remove_all(dir / "out");
  }
  // The unedited file is measured: the base of every case is sound.
  hostile::write_file(dir / "m.fits", fits(valid_maps()));
  const hostile::Outcome ok = hostile::run({"measure", "m.fits", "--out", "out"}, dir.path());
  hostile::check_clean(ok);
  CHECK(ok.exit_code == 0);
}
