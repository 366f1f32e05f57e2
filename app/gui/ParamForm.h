#pragma once
// A form generated from a params struct's visit() declarations: a spin box per number, a check box
// per flag, a combo box per named enum, a row of spin boxes per fixed-size number array, each with the
// declaration's help and range as its tooltip. Fields of other types (bubble lists, curve points,
// names) are edited elsewhere. The form edits a copy of
// the struct; value<P>() returns it.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QSpinBox>
#include <QWidget>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Params.h"

namespace osteo::app {

template <class T>
struct IsNumberArray : std::false_type {};
template <class E, size_t N>
struct IsNumberArray<std::array<E, N>> : std::is_arithmetic<E> {};

class ParamForm : public QWidget {
  Q_OBJECT
 public:
  explicit ParamForm(QWidget* parent = nullptr);

  template <class P>
  void edit(const P& params, std::vector<std::string> skip = {}) {
    clear();
    auto copy = std::make_shared<P>(params);
    object_ = copy;
    Builder b{this, std::move(skip)};
    copy->visit(b);
  }
  template <class P>
  P value() const {
    return *static_cast<const P*>(object_.get());
  }
  QWidget* field(const QString& name) const;  // the editor of a field, by its declared name
  void clear();

 signals:
  void changed();

 private:
  void addRow(const char* name, QWidget* editor, const QString& tip);
  static QString label(const char* name);  // "smooth_iterations" -> "Smooth iterations"

  struct Builder {
    ParamForm* form;
    std::vector<std::string> skip;
    template <class T>
    void operator()(const char* name, T& field, Range r, const char* help) {
      if (std::find(skip.begin(), skip.end(), name) != skip.end()) return;
      const double lo = std::isfinite(r.lo) ? r.lo : -1e9, hi = std::isfinite(r.hi) ? r.hi : 1e9;
      QString tip = QString::fromUtf8(help);
      if constexpr (std::is_same_v<T, bool>) {
        auto* box = new QCheckBox;
        box->setChecked(field);
        QObject::connect(box, &QCheckBox::toggled, form, [f = form, &field](bool v) {
          field = v;
          emit f->changed();
        });
        form->addRow(name, box, tip);
      } else if constexpr (std::is_integral_v<T>) {
        auto* box = new QSpinBox;
        box->setRange(int(std::max(lo, -2e9)), int(std::min(hi, 2e9)));
        box->setValue(int(field));
        QObject::connect(box, &QSpinBox::valueChanged, form, [f = form, &field](int v) {
          field = T(v);
          emit f->changed();
        });
        form->addRow(name, box, tip + QString(" [%1, %2]").arg(lo).arg(hi));
      } else if constexpr (std::is_floating_point_v<T>) {
        auto* box = new QDoubleSpinBox;
        // Enough decimals for small calibration factors (0.0008 g/cm^3 per HU) to survive.
        box->setDecimals(field != 0 && std::abs(field) < 0.01 ? 6 : std::abs(hi - lo) <= 10 ? 3 : 2);
        box->setSingleStep(std::abs(hi - lo) <= 1 ? 0.01 : std::abs(hi - lo) <= 10 ? 0.1 : 1.0);
        box->setRange(lo, hi);
        box->setValue(field);
        QObject::connect(box, &QDoubleSpinBox::valueChanged, form, [f = form, &field](double v) {
          field = T(v);
          emit f->changed();
        });
        form->addRow(name, box, tip + QString(" [%1, %2]").arg(lo).arg(hi));
      } else if constexpr (IsNumberArray<T>::value) {
        // A row of spin boxes: a plane's A, B, C, D, a force vector, clustering divisions.
        auto* row = new QWidget;
        auto* h = new QHBoxLayout(row);
        h->setContentsMargins(0, 0, 0, 0);
        for (size_t i = 0; i < field.size(); ++i) {
          auto* box = new QDoubleSpinBox;
          box->setObjectName(QString("%1_%2").arg(name).arg(i));
          box->setDecimals(std::is_integral_v<typename T::value_type> ? 0 : 3);
          box->setRange(std::max(lo, -1e9), std::min(hi, 1e9));
          box->setValue(double(field[i]));
          box->setToolTip(tip);
          QObject::connect(box, &QDoubleSpinBox::valueChanged, form, [f = form, &field, i](double v) {
            field[i] = typename T::value_type(v);
            emit f->changed();
          });
          h->addWidget(box);
        }
        form->addRow(name, row, tip);
      } else if constexpr (std::is_enum_v<T>) {
        // The enum's JSON names are its choices; values without a name end the list.
        auto* box = new QComboBox;
        std::vector<T> values;
        for (int i = 0; i < 16; ++i) {
          try {
            box->addItem(QString::fromStdString(nlohmann::json(T(i)).get<std::string>()));
            values.push_back(T(i));
          } catch (const std::exception&) {
            break;
          }
        }
        box->setCurrentIndex(int(std::find(values.begin(), values.end(), field) - values.begin()));
        QObject::connect(box, &QComboBox::currentIndexChanged, form, [f = form, &field, values](int i) {
          if (i < 0 || i >= int(values.size())) return;
          field = values[size_t(i)];
          emit f->changed();
        });
        form->addRow(name, box, tip);
      }
    }
  };

  QFormLayout* layout_ = nullptr;
  std::shared_ptr<void> object_;
};

}  // namespace osteo::app
