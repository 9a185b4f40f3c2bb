// write_mat (mat_file.hpp).
#include <cctype>
#include <set>

#include "imuwb/matlab/mat_file.hpp"
#include "matlab/matio_support.hpp"

namespace imuwb::matlab {
namespace {

using detail::VarPtr;

// A valid MATLAB identifier: a letter first, then letters, digits, '_'; at most 63 characters.
std::string identifier(const std::string& name, std::set<std::string>& taken) {
    std::string id;
    for (char c : name)
        id += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
    if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) id = "c_" + id;
    if (id.size() > 60) id.resize(60);
    std::string candidate = id;
    for (int k = 2; taken.count(candidate); ++k)
        candidate = id + "_" + std::to_string(k);
    taken.insert(candidate);
    return candidate;
}

VarPtr make_string(const std::string& s) {
    std::size_t dims[2] = {1, s.size()};
    return VarPtr(
        Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s.data()), 0));
}

VarPtr make_vector(const std::vector<double>& v) {
    std::size_t dims[2] = {v.size(), 1};
    return VarPtr(Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                const_cast<double*>(v.data()), 0));
}

VarPtr make_struct(const char* name, const std::vector<std::string>& fields) {
    std::vector<const char*> f;
    for (const auto& x : fields)
        f.push_back(x.c_str());
    std::size_t dims[2] = {1, 1};
    f.push_back(nullptr);  // the field list is NULL-terminated
    return VarPtr(Mat_VarCreateStruct2(name, 2, dims, f.data()));
}

class Builder {
  public:
    explicit Builder(std::string file) : file_(std::move(file)) {}
    void set(matvar_t* st, const std::string& field, VarPtr v) {
        if (!v) throw MatError(file_ + ": cannot create the field " + field);
        // Returns the field's previous value (if any), which is ours to free.
        if (matvar_t* old = Mat_VarSetStructFieldByName(st, field.c_str(), 0, v.get()))
            Mat_VarFree(old);
        (void)v.release();  // owned by the struct now
    }

  private:
    std::string file_;
};

// The 116-byte descriptive text of the header. It starts as MATLAB's own does ("MATLAB 5.0
// MAT-file"), which is what readers (and this project's format sniffer) look for first; matio
// would otherwise write the caller's text alone.
std::string header_text(MatVersion v) {
    return std::string(v == MatVersion::V73 ? "MATLAB 7.3 MAT-file" : "MATLAB 5.0 MAT-file") +
           ", written by IMU Workbench " IMUWB_VERSION " (session export)";
}

}  // namespace

void write_mat(const session::Session& s, const std::filesystem::path& file,
               const WriteOptions& options) {
    const std::string fname = file.string();
    for (const auto& c : s.channels)
        if (c.values.size() != s.time_s.size())
            throw MatError(fname + ": channel " + c.name + " has " +
                           std::to_string(c.values.size()) + " values for " +
                           std::to_string(s.time_s.size()) + " samples");
    std::set<std::string> taken = {"format",        "format_version",
                                   "time_s",        "names",
                                   "units",         "quantities",
                                   "source_path",   "rate_hz",
                                   "device_model",  "device_hardware_revision",
                                   "device_serial", "device_firmware",
                                   "metadata_json", "report_json"};
    std::vector<std::string> ids;
    for (const auto& c : s.channels)
        ids.push_back(identifier(c.name, taken));

    std::vector<std::string> top = {"format", "format_version", "time_s"};
    top.insert(top.end(), ids.begin(), ids.end());
    for (const char* f : {"names", "units", "quantities", "source_path", "rate_hz", "device_model",
                          "device_hardware_revision", "device_serial", "device_firmware",
                          "metadata_json", "report_json"})
        top.emplace_back(f);

    detail::LogCapture log;
    std::set<std::string> var_taken;
    const std::string var =
        identifier(options.variable.empty() ? "imu" : options.variable, var_taken);
    VarPtr st = make_struct(var.c_str(), top);
    if (!st) throw MatError(fname + ": cannot create the struct: " + log.taken());
    Builder b(fname);
    b.set(st.get(), "format", make_string("imu-workbench session"));
    b.set(st.get(), "format_version", make_vector({1.0}));
    b.set(st.get(), "time_s", make_vector(s.time_s));
    VarPtr names = make_struct(nullptr, ids), units = make_struct(nullptr, ids),
           quantities = make_struct(nullptr, ids);
    if (!names || !units || !quantities) throw MatError(fname + ": cannot create the structs");
    for (std::size_t i = 0; i < s.channels.size(); ++i) {
        const auto& c = s.channels[i];
        b.set(st.get(), ids[i], make_vector(c.values.to_vector()));
        b.set(names.get(), ids[i], make_string(c.name));
        b.set(units.get(), ids[i], make_string(c.unit));
        b.set(quantities.get(), ids[i], make_string(session::to_string(c.quantity)));
    }
    b.set(st.get(), "names", std::move(names));
    b.set(st.get(), "units", std::move(units));
    b.set(st.get(), "quantities", std::move(quantities));
    b.set(st.get(), "source_path", make_string(s.source_path));
    b.set(st.get(), "rate_hz", make_vector({s.rate_hz}));
    b.set(st.get(), "device_model", make_string(s.device.model));
    b.set(st.get(), "device_hardware_revision", make_string(s.device.hardware_revision));
    b.set(st.get(), "device_serial", make_string(s.device.serial));
    b.set(st.get(), "device_firmware", make_string(s.device.firmware));
    b.set(st.get(), "metadata_json", make_string(s.metadata.dump()));
    b.set(st.get(), "report_json", make_string(session::to_json(s.report).dump()));

    // Write beside the target, then rename: an existing file is never left half-written.
    const std::filesystem::path tmp = file.string() + ".tmp";
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    {
        detail::FilePtr mat(
            Mat_CreateVer(tmp.string().c_str(), header_text(options.version).c_str(),
                          options.version == MatVersion::V73 ? MAT_FT_MAT73 : MAT_FT_MAT5));
        if (!mat) throw MatError(fname + ": cannot create the file: " + log.taken());
        const auto comp = options.compress && options.version == MatVersion::V5
                              ? MAT_COMPRESSION_ZLIB
                              : MAT_COMPRESSION_NONE;
        if (Mat_VarWrite(mat.get(), st.get(), comp) != 0) {
            const std::string why = log.taken();
            mat.reset();
            std::filesystem::remove(tmp, ec);
            throw MatError(fname + ": writing failed" + (why.empty() ? std::string() : ": " + why));
        }
    }
    std::filesystem::rename(tmp, file, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw MatError(fname + ": cannot move the written file into place: " + ec.message());
    }
}

}  // namespace imuwb::matlab
