#include "DicomFixtures.h"

#include <gdcmAttribute.h>
#include <gdcmWriter.h>

#include <filesystem>
#include <stdexcept>

namespace osteo::test {

DicomSeriesSpec rampSeries(int slices, double sliceMm) {
  DicomSeriesSpec s;
  for (int k = 0; k < slices; ++k) {
    DicomSlice sl;
    sl.fileName = "slice" + std::to_string(k) + ".dcm";
    sl.position = {-10.0, 20.0, 5.0 + k * sliceMm};
    sl.hu.resize(s.rows * s.columns);
    for (int j = 0; j < s.rows; ++j)
      for (int i = 0; i < s.columns; ++i) sl.hu[i + s.columns * j] = int16_t(100 * k - 500 + i);
    s.slices.push_back(sl);
  }
  return s;
}

// The data set is written element by element (gdcm::ImageWriter rewrites the geometry of 2D images).
void writeDicomSeries(const DicomSeriesSpec& spec, const std::string& folder) {
  std::filesystem::create_directories(folder);
  int instance = 0;
  for (const DicomSlice& sl : spec.slices) {
    gdcm::Writer w;
    w.GetFile().GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
    gdcm::DataSet& ds = w.GetFile().GetDataSet();
    auto put = [&ds](const auto& attribute) { ds.Replace(attribute.GetAsDataElement()); };
    const std::string sop = spec.seriesUid + "." + std::to_string(++instance);
    put(gdcm::Attribute<0x0008, 0x0016>{"1.2.840.10008.5.1.4.1.1.2"});
    put(gdcm::Attribute<0x0008, 0x0018>{sop.c_str()});
    put(gdcm::Attribute<0x0008, 0x0060>{"CT"});
    put(gdcm::Attribute<0x0008, 0x0070>{"OsteoMesh test"});
    put(gdcm::Attribute<0x0018, 0x0060>{120});
    put(gdcm::Attribute<0x0020, 0x000e>{spec.seriesUid.c_str()});
    gdcm::Attribute<0x0020, 0x0032> position;
    for (unsigned a = 0; a < 3; ++a) position.SetValue(sl.position[a], a);
    put(position);
    gdcm::Attribute<0x0020, 0x0037> orientation;
    const double cosines[6] = {1, 0, 0, 0, 1, 0};
    for (unsigned a = 0; a < 6; ++a) orientation.SetValue(cosines[a], a);
    put(orientation);
    put(gdcm::Attribute<0x0028, 0x0002>{1});
    put(gdcm::Attribute<0x0028, 0x0004>{"MONOCHROME2"});
    put(gdcm::Attribute<0x0028, 0x0010>{uint16_t(spec.rows)});
    put(gdcm::Attribute<0x0028, 0x0011>{uint16_t(spec.columns)});
    gdcm::Attribute<0x0028, 0x0030> spacing;
    spacing.SetValue(spec.pixelMm, 0);
    spacing.SetValue(spec.pixelMm, 1);
    put(spacing);
    put(gdcm::Attribute<0x0028, 0x0100>{16});
    put(gdcm::Attribute<0x0028, 0x0101>{16});
    put(gdcm::Attribute<0x0028, 0x0102>{15});
    put(gdcm::Attribute<0x0028, 0x0103>{0});
    put(gdcm::Attribute<0x0028, 0x1052>{spec.intercept});
    put(gdcm::Attribute<0x0028, 0x1053>{1.0});
    std::vector<uint16_t> stored(sl.hu.size());
    for (size_t i = 0; i < stored.size(); ++i) stored[i] = uint16_t(sl.hu[i] - spec.intercept);
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetVR(gdcm::VR::OW);
    pixels.SetByteValue(reinterpret_cast<const char*>(stored.data()), uint32_t(stored.size() * 2));
    ds.Replace(pixels);
    w.SetFileName((std::filesystem::path(folder) / sl.fileName).c_str());
    if (!w.Write()) throw std::runtime_error("cannot write test DICOM " + sl.fileName);
  }
}

}  // namespace osteo::test
