// The "Hex Mesh" toolbar: one action, Match Interface, which applies the filter to the two
// pipeline sources selected in the Pipeline Browser (a message box says what to do otherwise).
#pragma once

#include <QActionGroup>

class pqHexMatchToolbar : public QActionGroup {
    Q_OBJECT
public:
    explicit pqHexMatchToolbar(QObject* parent);
    ~pqHexMatchToolbar() override = default;

private Q_SLOTS:
    void matchSelected();
};
