// The "Hex Mesh" toolbar (pqHexMatchToolbar.h).
#include "pqHexMatchToolbar.h"

#include <pqActiveObjects.h>
#include <pqApplicationCore.h>
#include <pqCoreUtilities.h>
#include <pqObjectBuilder.h>
#include <pqOutputPort.h>
#include <pqPipelineSource.h>
#include <pqProxySelection.h>
#include <pqServer.h>
#include <pqUndoStack.h>
#include <vtkSMProxy.h>

#include <QAction>
#include <QMap>
#include <QMessageBox>

#include <algorithm>

pqHexMatchToolbar::pqHexMatchToolbar(QObject* parent) : QActionGroup(parent) {
    auto* match = new QAction(tr("Match Interface"), this);
    match->setObjectName("actionHexMatchInterface");
    match->setToolTip(tr("Match Interface: make the interface between the two selected hex "
                         "meshes conforming and merge them (select two sources in the Pipeline "
                         "Browser with Ctrl+click)"));
    this->addAction(match);
    this->setExclusive(false);
    QObject::connect(match, &QAction::triggered, this, &pqHexMatchToolbar::matchSelected);
}

void pqHexMatchToolbar::matchSelected() {
    QList<pqOutputPort*> ports;
    for (pqServerManagerModelItem* item : pqActiveObjects::instance().selection()) {
        if (auto* port = qobject_cast<pqOutputPort*>(item))
            ports.push_back(port);
        else if (auto* source = qobject_cast<pqPipelineSource*>(item))
            ports.push_back(source->getOutputPort(0));
    }
    if (ports.size() != 2) {
        // Window-modal and not blocking: the user reads it, closes it, selects and tries again.
        auto* box = new QMessageBox(
            QMessageBox::Warning, tr("Match Interface"),
            tr("Match Interface needs two hex meshes: select exactly two sources in the Pipeline "
               "Browser (Ctrl+click), then press Match Interface again. %1 selected now.")
                .arg(ports.size()),
            QMessageBox::Ok, pqCoreUtilities::mainWidget());
        box->setObjectName("HexMatchSelectTwoSources");
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->open();
        return;
    }
    // A is the source that was created first, so the choice does not depend on click order.
    std::sort(ports.begin(), ports.end(), [](pqOutputPort* x, pqOutputPort* y) {
        return x->getSource()->getProxy()->GetGlobalID() <
               y->getSource()->getProxy()->GetGlobalID();
    });
    QMap<QString, QList<pqOutputPort*>> inputs;
    inputs["InputA"].push_back(ports[0]);
    inputs["InputB"].push_back(ports[1]);
    BEGIN_UNDO_SET(tr("Match Interface"));
    pqApplicationCore::instance()->getObjectBuilder()->createFilter("filters", "MatchInterface",
                                                                    inputs, ports[0]->getServer());
    END_UNDO_SET();
}
